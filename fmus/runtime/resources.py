"""File names of the data an FMU carries in its ``resources/`` folder (the build copies the files
there, the slaves open them from there)."""

AERO_DATABASE = "aero_database.json"
"""The aerodynamic database (HvVehicle, HvController: the controller's nominal model)."""

REFERENCE_TRAJECTORY = "reference_trajectory.csv"
"""The default reference trajectory table (HvReference's ``trajectory`` parameter)."""

COMPILED_LIBRARY = "compiled_functions.so"
"""The shared library of the FMU's CasADi functions compiled to C (HvVehicle, HvController;
absent when the build found no C compiler)."""

COMPILED_MANIFEST = "compiled_functions.json"
"""What the library holds: its functions, its platform, the hash of the data it was built from."""
