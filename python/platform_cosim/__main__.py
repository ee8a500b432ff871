"""``python -m platform_cosim``: the paper's runner, the same as ``platform-cosim run``
(:mod:`platform_cosim.experiments.paper`, whose options and exit status it has)."""

import sys

from .experiments.paper import main

if __name__ == "__main__":
    sys.exit(main(prog="python -m platform_cosim"))
