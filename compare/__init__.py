"""Where fem_beam and amm meet: comparisons, studies, reports and the CLI."""
