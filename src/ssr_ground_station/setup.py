from setuptools import find_packages, setup

package_name = "ssr_ground_station"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="Avionics model team",
    maintainer_email="avionics@example.org",
    description="A ground station outside the aircraft: SSR interrogations and an ADS-B receiver decoding with pyModeS",
    license="Apache-2.0",
    entry_points={"console_scripts": ["ssr_ground_station = ssr_ground_station.node:main"]},
)
