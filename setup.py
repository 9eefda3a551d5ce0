# Copyright 2026 The attitude_sim authors
# SPDX-License-Identifier: Apache-2.0
"""ament_python build of attitude_sim; console scripts land in lib/attitude_sim for ros2 run."""

from glob import glob

from setuptools import find_packages, setup

PACKAGE = 'attitude_sim'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(include=[PACKAGE, PACKAGE + '.*']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
        ('share/' + PACKAGE + '/config', glob('config/*.yaml')),
        ('share/' + PACKAGE + '/launch', glob('launch/*.py')),
        # RViz2, Foxglove and PlotJuggler layouts of the plant's topics.
        ('share/' + PACKAGE + '/layouts', glob('layouts/*')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='attitude_sim maintainers',
    maintainer_email='maintainers@attitude-sim.dev',
    description='Rigid-body spacecraft attitude plant and attitude conversions for ROS 2.',
    license='Apache-2.0',
    tests_require=['pytest'],
    entry_points={
        'console_scripts': [
            'attitude_node = attitude_sim.nodes.attitude_node:main',
            'conversion_node = attitude_sim.nodes.conversion_node:main',
            'attitude_convert = attitude_sim.tools.convert_cli:main',
            'slew_controller = attitude_sim.nodes.slew_controller:main',
            'bdot_controller = attitude_sim.nodes.bdot_controller:main',
            'attitude_estimator = attitude_sim.nodes.attitude_estimator:main',
            'attitude_record = attitude_sim.tools.recorder:main',
            'attitude_plot = attitude_sim.tools.plot:main',
            'attitude_demo = attitude_sim.tools.demo:main',
        ],
    },
)
