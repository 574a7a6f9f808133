# second half of an extends cycle
extends: cycle_a.yaml
aebcheck: 1
name: cycle_b
