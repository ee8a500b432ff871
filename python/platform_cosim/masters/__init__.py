"""Co-simulation masters and the FMU access under them.

- :mod:`.fmu`: one FMU archive and its instances through fmpy (``load_fmu``, ``open_pair``),
  FMI 2.0 or 3.0 alike, every failure a ``PlatformError`` carrying the FMU's own log lines;
- :mod:`.fmi3_view`: the FMI 2 names of an FMI 3 model's variables (``q[1]`` is element 1 of
  the array ``q``) and how a list of them is read and written whole-array;
- :mod:`.closed_loop`: the two-FMU loop PneumaticPlatform + CascadeController (``simulate``,
  ``Trajectory``), Gauss-Seidel at 1 ms (docs/specification.md §6);
- :mod:`.motion_system`: MotionSystem.fmu (plant and controller in one) at any communication step;
- :mod:`.jacobi`: the project's Jacobi master, stepping like fmpy.ssp, libcosim or ECOS;
- :mod:`.ssp`: writes and reads the SSP packages (PlatformLoop, MotionSystem, CueingChain);
- :mod:`.external`: runs an SSP in the external masters (fmpy.ssp, libcosim, ECOS), and FMI 3
  FMUs in ECOS (``run_ecos_fmi3``);
- :mod:`.rust_cli`: the Rust ``platform`` CLI's in-process run, to compare against;
- :mod:`.timing`: step counts and the record limit shared by the masters.
"""
