"""casplan: PDDL+ planning via Constraint Answer Set Programming."""
__version__ = "0.1.0"
