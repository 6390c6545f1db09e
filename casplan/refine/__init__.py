"""The refinement stage, the paper's "discretize and validate" (section 4).

An answer of the solver is decoded once (``answer.decode``: steps and their
times, happenings, copies of durative actions, flow contexts used); the timed
plan is read off it (``answer.timed_plan``). Where the validator rejects that
plan, ``expansion.Refiner`` decides what the encoding gets: checkpoints at an
instant inside a step, a finer discretisation of the flows, room for a
requirement met too closely to survive printing, or a constraint that forbids
the candidate. casplan/planner.py runs the loop.
"""
