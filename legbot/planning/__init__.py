"""Path and grid planning shared by methods."""
