from setuptools import find_packages, setup

package_name = "view_node"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={package_name: ["static/*.html", "static/*.js", "static/*.css"]},
    include_package_data=True,
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=False,
    maintainer="Avionics model team",
    maintainer_email="avionics@example.org",
    description="Teaching view: the architecture picture and the cockpit displays, live in a browser (websocket bridge)",
    license="Apache-2.0",
    entry_points={"console_scripts": ["view_node = view_node.node:main"]},
)
