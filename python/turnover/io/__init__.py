"""Output files of a run: observables (xarray -> netCDF/HDF5) and trajectories (GSD)."""
