"""The jobs behind the ``biped-slope`` sub-commands (the scripts in agents/ call these)."""
