"""ssl_env package."""
