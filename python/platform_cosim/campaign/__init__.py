"""Simulation campaigns (issue 20): many runs of the FMUs as data, on ``dask.distributed``.

A campaign file (TOML, :mod:`.schema`) names the system (the two-FMU loop or MotionSystem),
the runs, the communication step, the parameters to vary (:mod:`.samplers`) and the metrics
to keep. :mod:`.engine` runs one task per sample (serially, on a ``LocalCluster`` or on an
existing cluster), :mod:`.evaluators` is the task (FMUs unpacked once per worker), :mod:`.results`
keeps the rows (Parquet and CSV, resumable), :mod:`.summary` the percentiles and requirement
failure fractions. ``python -m platform_cosim.campaign --help``; docs/campaigns.md.
"""
