"""Parameter sweeps and tuning (issue 5): ``npgc sweep FILE`` and ``npgc tune FILE``.

* :mod:`.spec` -- the sweep and tune files (YAML, pydantic, located errors) and their plans
* :mod:`.target` -- what a run simulates; the worker-side runtime (kernel, DART worlds)
* :mod:`.summary` -- the metrics of a run (fictive rhythm, flattened gait summary)
* :mod:`.expr` -- the safe expression language of objectives
* :mod:`.engine` -- local worker processes or a Dask cluster
* :mod:`.store` -- append-only rows, consolidated Parquet/CSV tables
* :mod:`.sweep`, :mod:`.tune` -- the two commands
* :mod:`.vector` -- many bodyless variants in one kernel call

See docs/sweeps.md.
"""
