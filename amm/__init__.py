"""Assumed-mode model of the paper (FOAM, TLAM): filled in by the AMM issue."""
