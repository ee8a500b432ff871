"""Motion cueing: the vehicle → MotionCueing → MotionSystem chain through the FMUs.

- :mod:`.chain`: the chain (and the vehicle alone) through fmpy, each run in a child python;
- :mod:`.manoeuvres`: the four manoeuvres, their metrics and plots (``platform-cosim cueing``);
- :mod:`.metrics`: the vestibular models and cue metrics;
- :mod:`.plots`: the per-manoeuvre figure;
- :mod:`.vehicle_cues`: the vehicle's cues as CSV for the Rust CLI (``platform-cosim vehicle-cues``).
"""
