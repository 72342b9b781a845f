# Seed §4.1, Table 2: a 3-DOF parallel micro-platform whose embedded four-bar is a function
# generator sized by Freudenstein's equation (Eqs. 6-7).
name: platform-3dof
mechanism:
  kind: parallel-platform-3dof   # seed Fig. 3: frame link 2p, two symmetric legs a-b, platform 2c, tip M at height h
  p_um: 30
  h_um: 50
synthesis:
  method: freudenstein
  precision_pairs_deg: [[105, 37], [115, 59], [135, 81]]   # (phi_i, psi_i)
material: silicon                # a named preset, or a mapping (E_GPa, nu, ...)
process:
  # DRIE, not the seed's RIE (§4.1, Fig. 5): RIE's 10 µm trench asks for 114 µm hinge arcs whose joints
  # translate under the joint forces until a knee pin meets its socket (the links at P come within 17° of
  # collinear); DRIE's 5 µm trench lets a 220° hinge fit, and it keeps its centre. README "Design loop".
  etch: drie
  depth_um: 50
layout:
  scale: auto                    # Table 2's 22-36 µm links are too short for hinges: the design loop grows the device
# validation (on by default): the design loop validates the drawn device and compensates the synthesis
# (kinematics.compensate) until the device's platform angles meet the 1° budget at the pairs
