# apps/: command-line executables.
