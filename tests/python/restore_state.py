"""Helper of test_fmu.py: in a fresh process, restore a serialized FMU state and continue.

usage: restore_state.py FMU STATE_FILE N_FROM N_TO OUT_FILE
"""

import json
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

fmu, state_file, k0, k1, out = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
H = 1e-5
md = read_model_description(fmu)
v = {x.name: x.valueReference for x in md.modelVariables}
s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu), modelIdentifier=md.coSimulation.modelIdentifier, instanceName="fresh")
s.instantiate()
with open(state_file, "rb") as f:
    state = s.deSerializeFMUstate(f.read())
s.setFMUstate(state)
values = []
for k in range(k0, k1):
    s.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
    values.append(s.getReal([v["deflection"], v["contact_force"]]))
with open(out, "w") as f:
    json.dump([[x.hex() for x in row] for row in values], f)
