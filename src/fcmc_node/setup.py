from setuptools import find_packages, setup

package_name = "fcmc_node"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={"fcmc_node": ["schedules/*.yaml"]},
    include_package_data=True,
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="Avionics model team",
    maintainer_email="avionics@example.org",
    description="Fuel control and monitoring computers (FCMC): fuel quantity, CG, feed and transfer sequence, "
                "fuel alerts, ARINC 429 outputs",
    license="Apache-2.0",
    entry_points={"console_scripts": ["fcmc_node = fcmc_node.node:main"]},
)
