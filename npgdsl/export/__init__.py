"""Exchange formats: a checked model written for other simulators.

``npgdsl.export.lems``: a bodyless circuit as a LEMS file that pylems runs
(``npgc export --lems FILE CIRCUIT``; docs/exchange.md).

Like the rest of the language, nothing here imports the body, the sweeps or
the command line.
"""
