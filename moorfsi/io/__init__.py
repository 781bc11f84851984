"""Results folders, tables and plots."""
