"""maglev_cosim: fmpy-based tooling for the maglev Stewart platform FMUs.

- validate: fmpy's validation of every FMU under target/fmu (FMI 2.0 and 3.0), plus a short
  simulate_fmu run of each;
- run: an SSP co-simulation runner on fmpy's FMU2Slave / FMU3Slave with the Rust master's
  algorithm and CSV (see maglev_cosim.runner);
- crosscheck: the Rust master and this runner on the same system, to 1e-12;
- sweep: parameter sweeps and Monte Carlo studies on dask.distributed (maglev_cosim.sweep);
- plot: result CSV -> PNG figures with units.
"""

__version__ = "0.1.0"

from .fmu import CosimError  # noqa: F401
