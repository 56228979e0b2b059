"""Scene-file text shared by the tests: the paper's Table I beam and hub as TOML."""

PAPER_BEAM_AND_HUB = """[beam]
length = 10.0
area = 7.3025e-5
second_moment = 8.0265e-9
density = 2653.8
youngs_modulus = 6.9268e10
[hub]
radius = 1.0
inertia = 500.0
"""
