"""Built-in aircraft files (TOML)."""
