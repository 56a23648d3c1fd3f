# Copyright 2026 adrc_attitude maintainers
# SPDX-License-Identifier: Apache-2.0
from glob import glob

from setuptools import find_packages, setup

package_name = "adrc_attitude"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(include=["adrc_attitude", "adrc_attitude.*", "sim_plant",
                                    "sim_plant.*"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", glob("config/*.yaml") + glob("config/*.json")),
        ("share/" + package_name + "/config/paper", glob("config/paper/*.yaml")),
        ("share/" + package_name + "/config/onoff", glob("config/onoff/*.yaml")),
        ("share/" + package_name + "/config/dds", glob("config/dds/*.xml")),
    ] + [
        ("share/" + package_name + "/" + d, glob(d + "/*.yaml"))
        for d in sorted(glob("config/tuned/*"))
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="adrc_attitude maintainers",
    maintainer_email="adrc-attitude@example.com",
    description="Turntable attitude loop: relay and enhanced ADRC, simulated plant, tools.",
    license="Apache-2.0",
    tests_require=["pytest"],
    entry_points={
        "console_scripts": [
            "simulate = adrc_attitude.tools.simulate:entry",
            "compare = adrc_attitude.tools.compare:entry",
            "phase-plane = adrc_attitude.tools.phase_plane:entry",
            "controller = adrc_attitude.nodes.controller:main",
            "sequencer = adrc_attitude.nodes.sequencer:main",
            "plant = sim_plant.plant_node:main",
            "bench = adrc_attitude.tools.bench:entry",
            "recorder = adrc_attitude.nodes.recorder:main",
            "mirror = adrc_attitude.nodes.mirror:main",
            "report = adrc_attitude.tools.report:entry",
            "replay = adrc_attitude.nodes.replay:entry",
            "rerun = adrc_attitude.tools.rerun:entry",
            "robustness = adrc_attitude.tools.robustness:entry",
            "timing = adrc_attitude.tools.timing:entry",
            "live-acceptance = adrc_attitude.tools.live_acceptance:entry",
            "tune = adrc_attitude.tools.tune:entry",
            "benchmarks = adrc_attitude.tools.benchmarks:entry",
            "ablation = adrc_attitude.tools.ablation:entry",
        ],
    },
)
