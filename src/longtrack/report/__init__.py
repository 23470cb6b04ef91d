"""The report: numbers from tables (never a solve), figures, claims, rendering.  Imports
core, loads and the studies' settings and roles."""
