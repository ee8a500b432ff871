"""Co-simulation masters and the FMU access under them.

- :mod:`.fmu`: one FMU archive and its instances through fmpy (``load_fmu``, ``open_pair``),
  every failure a ``PlatformError`` carrying the FMU's own log lines;
- :mod:`.closed_loop`: the two-FMU loop PneumaticPlatform + CascadeController (``simulate``,
  ``Trajectory``), Gauss-Seidel at 1 ms (docs/specification.md §6);
- :mod:`.motion_system`: MotionSystem.fmu (plant and controller in one) at any communication step;
- :mod:`.jacobi`: the project's Jacobi master, stepping like fmpy.ssp, libcosim or ECOS;
- :mod:`.ssp`: writes and reads the SSP packages (PlatformLoop, MotionSystem, CueingChain);
- :mod:`.external`: runs an SSP in the external masters (fmpy.ssp, libcosim, ECOS);
- :mod:`.rust_cli`: the Rust ``platform`` CLI's in-process run, to compare against;
- :mod:`.timing`: step counts and the record limit shared by the masters.
"""
