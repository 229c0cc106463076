# tests/integration — placeholder.
