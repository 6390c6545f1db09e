"""The fixed plans of the fake planners, by 'folder/problem': (time, action, duration).

generator-linear/p01 is SMTPlan+'s plan (VAL: valid); generator-linear/p02 stretches
its refuel to 15 time units (VAL: invalid, duration); generator-linear/p03 is
casplan's (valid); car-linear/p01 is SMTPlan+'s plan (VAL: valid).
"""
PLANS = {
    "generator-linear/p01": [("0.0", "generate gen", "1000.0"), ("990.0", "refuel gen tank1", "10.0")],
    "generator-linear/p02": [("0.0", "generate gen", "1000.0"), ("0.0", "refuel gen tank2", "15.0")],
    "generator-linear/p03": [("0.0", "generate gen", "1000.0"), ("0.0", "refuel gen tank1", "10.0"),
                             ("0.0", "refuel gen tank2", "10.0")],
    "car-linear/p01": [("0.0", "accelerate", None), ("1.0", "decelerate", None),
                       ("31.0", "decelerate", None), ("32.0", "stop", None)],
}


def key(problem: str) -> str:
    """'.../generator-linear/p01.pddl' -> 'generator-linear/p01'."""
    parts = problem.replace("\\", "/").split("/")
    return f"{parts[-2]}/{parts[-1].rsplit('.', 1)[0]}"
