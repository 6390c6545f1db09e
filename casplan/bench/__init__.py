"""``casplan bench``: benchmarks as a product.

One module per concern: ``suite`` finds the instances, ``measure`` runs one
process and measures it as the OS sees it, ``extract`` reads plans out of
planners' outputs, ``check`` is the validation step, ``session`` schedules the
runs, ``report`` writes the CSV and the Markdown, ``plot`` draws the PNGs.
"""
