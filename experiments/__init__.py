"""Experiments comparing simulation with theory; claims ledgers; report; the ``legval`` CLI."""
