"""The experiments: references, metrics and the studies run through the FMUs.

- :mod:`.references`: the paper's pulse and sine runs, custom references (callables, CSV);
- :mod:`.metrics`: the metrics and minimum results of docs/specification.md §6;
- :mod:`.paper`: the paper's runner (``platform-cosim run``, ``python -m platform_cosim``);
- :mod:`.step_sizes`: the communication-step study (``platform-cosim step-sizes``);
- :mod:`.robustness`: the payload × mode × design sweep (``platform-cosim robustness``);
- :mod:`.decoupling`: the decoupling study of cascade_ff (``platform-cosim decoupling``);
- :mod:`.bench`: the speed of the fmpy loop and of MotionSystem (``platform-cosim bench``).
"""
