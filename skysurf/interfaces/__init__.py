"""skysurf.interfaces: the value types that cross layers, in leaf modules.

Each module here imports nothing from skysurf but other leaf modules (units, errors), so the
brain (agent, cooperation, guidance, maps, planning, sensors), the FDM, the simulation and the
scenario schema can all share these types without importing each other; importing one never
loads JSBSim, the world's truth or the simulation.
"""
