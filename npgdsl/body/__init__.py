"""The cat's body: body files, Brown-Scott-Loeb muscles, the DART world and the coupling loop.

Modules: ``muscles`` (compiled muscle kernel, the body half of the kernel ABI),
``schema`` (the body file), ``scenario`` (scenario files), ``world`` (DART),
``bind`` (circuit -> B/BI/BS), ``sim`` (the coupling loop). See docs/body.md.
"""
