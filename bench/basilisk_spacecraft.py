# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""
The Basilisk side of ``bench/bench_spacecraft.py``: hub, reaction wheels, gravity gradient.

Like ``bench/basilisk_baseline.py`` this runs in a subprocess with ``PYTHONPATH=bench/.site``
(Basilisk, pinned in ``bench/requirements-bench.txt``, is a peer to compare with, never a
dependency). Protocol: a JSON job on stdin, one JSON line on stdout::

    {"inertia": 3x3 (whole spacecraft, wheels locked), "q0": [x, y, z, w], "omega0": [3],
     "wheels": [{"axis": [3], "spin_inertia": J, "speed": W0, "max_torque": u, "viscous": c},
                ...],
     "motor_torques": [[t_start, [u_1, ..., u_N]], ...] (zero-order hold),
     "mu": m^3/s^2, "r0": [3], "v0": [3] (ECI, the orbit at t = 0),
     "magnetic": {"g10": nT, "g11": nT, "h11": nT, "radius": m, "dipole": [3],
                  "max_dipole": A m^2} or null,
     "dt": s, "duration": s, "sample": s, "repeats": int}

Basilisk's balanced wheels take the hub inertia as the whole spacecraft's with the wheels
locked, as attitude_sim does (measured: with the wheels' inertia subtracted from the hub the two
disagree by an amount proportional to ``Js``; without, they agree to 2e-13 rad with the wheels
at rest and no torques), so ``inertia`` goes to the hub unchanged. Its translation is
integrated (point-mass Earth) from the given ``r0, v0`` with the same RK4 at ``dt``. The field
of ``magneticFieldCenteredDipole`` is Earth-fixed with no planet rotation message: it does not
turn (the cost is what is compared there). Returns the best wall time of ``ExecuteSimulation``
over ``repeats``, the task steps, and the samples: attitude (MRP converted to our quaternion,
as basilisk_baseline does, whose helpers this script imports), body rates and wheel speeds.
"""

import json
import sys

from basilisk_baseline import mrp_from_quaternion, quaternions_from_mrp, timed_segments
import numpy as np


def run(job):
    """Build, run and time one simulation; return its record."""
    from Basilisk.architecture import messaging
    from Basilisk.simulation import (GravityGradientEffector, magneticFieldCenteredDipole,
                                     MtbEffector, reactionWheelStateEffector, spacecraft)
    from Basilisk.utilities import simIncludeGravBody, simIncludeRW, SimulationBaseClass

    sim = SimulationBaseClass.SimBaseClass()
    process = sim.CreateNewProcess('dynamics')
    process.addTask(sim.CreateNewTask('craft', int(round(job['dt'] * 1e9))))
    craft = spacecraft.Spacecraft()
    craft.ModelTag = 'craft'
    factory = simIncludeRW.rwFactory()
    for wheel in job['wheels']:
        factory.create('custom', list(wheel['axis']), Js=float(wheel['spin_inertia']),
                       Omega=float(wheel['speed']) * 60.0 / (2.0 * np.pi),
                       u_max=float(wheel['max_torque']), useRWfriction=True,
                       cViscous=float(wheel['viscous']))
    craft.hub.mHub = 100.0
    craft.hub.r_BcB_B = [[0.0], [0.0], [0.0]]
    craft.hub.IHubPntBc_B = [list(map(float, row)) for row in job['inertia']]
    craft.hub.sigma_BNInit = [[float(v)] for v in mrp_from_quaternion(job['q0'])]
    craft.hub.omega_BN_BInit = [[float(v)] for v in job['omega0']]
    craft.hub.r_CN_NInit = [[float(v)] for v in job['r0']]
    craft.hub.v_CN_NInit = [[float(v)] for v in job['v0']]
    wheels = reactionWheelStateEffector.ReactionWheelStateEffector()
    factory.addToSpacecraft('wheels', wheels, craft)
    command = messaging.ArrayMotorTorqueMsgPayload()
    schedule = job['motor_torques']
    command.motorTorque = list(schedule[0][1])
    command_message = messaging.ArrayMotorTorqueMsg().write(command)
    wheels.rwMotorCmdInMsg.subscribeTo(command_message)
    gravity = simIncludeGravBody.gravBodyFactory()
    earth = gravity.createEarth()
    earth.isCentralBody = True
    earth.mu = float(job['mu'])
    gravity.addBodiesTo(craft)
    sim.AddModelToTask('craft', wheels, 2)
    sim.AddModelToTask('craft', craft, 1)
    if job.get('gravity_gradient', True):
        gradient = GravityGradientEffector.GravityGradientEffector()
        gradient.ModelTag = 'gravityGradient'
        gradient.addPlanetName(earth.planetName)
        craft.addDynamicEffector(gradient)
        sim.AddModelToTask('craft', gradient, 1)
    magnetic = job.get('magnetic')
    if magnetic:
        field = magneticFieldCenteredDipole.MagneticFieldCenteredDipole()
        field.ModelTag = 'field'
        field.g10, field.g11, field.h11 = (magnetic['g10'] * 1e-9, magnetic['g11'] * 1e-9,
                                           magnetic['h11'] * 1e-9)
        field.planetRadius = magnetic['radius']
        field.addSpacecraftToModel(craft.scStateOutMsg)
        torquers = MtbEffector.MtbEffector()
        torquers.ModelTag = 'torquers'
        parameters = messaging.MTBArrayConfigMsgPayload()
        parameters.numMTB = 3
        parameters.GtMatrix_B = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
        parameters.maxMtbDipoles = [float(magnetic['max_dipole'])] * 3
        dipole = messaging.MTBCmdMsgPayload()
        dipole.mtbDipoleCmds = [float(v) for v in magnetic['dipole']]
        parameter_message = messaging.MTBArrayConfigMsg().write(parameters)
        dipole_message = messaging.MTBCmdMsg().write(dipole)
        torquers.mtbParamsInMsg.subscribeTo(parameter_message)
        torquers.mtbCmdInMsg.subscribeTo(dipole_message)
        torquers.magInMsg.subscribeTo(field.envOutMsgs[0])
        craft.addDynamicEffector(torquers)
        sim.AddModelToTask('craft', field, 3)
        sim.AddModelToTask('craft', torquers, 1)
    sample_ns = int(round(job['sample'] * 1e9))
    attitude = craft.scStateOutMsg.recorder(sample_ns)
    speeds = wheels.rwSpeedOutMsg.recorder(sample_ns)
    sim.AddModelToTask('craft', attitude)
    sim.AddModelToTask('craft', speeds)
    sim.InitializeSimulation()

    def switch(k):
        command.motorTorque = list(schedule[k][1])
        command_message.write(command, sim.TotalSim.CurrentNanos)

    wall = timed_segments(sim, [t for t, _ in schedule], job['duration'], switch)
    count = len(job['wheels'])
    return {
        'wall': wall,
        'steps': int(round(job['duration'] / job['dt'])),
        'times': (np.asarray(attitude.times()) * 1e-9).tolist(),
        'q': quaternions_from_mrp(attitude.sigma_BN).tolist(),
        'omega': np.asarray(attitude.omega_BN_B).tolist(),
        'wheel_speeds': np.asarray(speeds.wheelSpeeds)[:, :count].tolist(),
    }


def main():
    """Read the job from stdin, run it ``repeats`` times, print the best as JSON."""
    job = json.load(sys.stdin)
    import Basilisk
    best = None
    for _ in range(max(1, int(job.get('repeats', 1)))):
        record = run(job)
        if best is None or record['wall'] < best['wall']:
            best = record
    print(json.dumps(dict(best, version=getattr(Basilisk, '__version__', 'unknown'))))


if __name__ == '__main__':
    main()
