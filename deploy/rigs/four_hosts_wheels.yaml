# The rig on four hosts with the wheel chain (deploy/rigs/README.md, "The wheel host"): the
# three hosts of three_hosts.yaml plus a wheel host, which runs wheel_bridge and
# wheel_emulator on vcan0. This machine's kernel has no vcan, so the wheel host is a
# user-mode Linux guest (guest: uml) booted in its namespace, its eth0 a TAP device bridged to
# the namespace's link into the switch.
#   deploy/hil run --rig deploy/rigs/four_hosts_wheels.yaml --wheels emulator --clock lockstep
name: four_wheels
network:
  subnet: 10.77.5.0/24          # exists only inside the namespaces below (and the guest)
hosts:
  sim:    {address: 10.77.5.11, interface: eth0, namespace: adcs-4w-sim}
  flight: {address: 10.77.5.12, interface: eth0, namespace: adcs-4w-flight}
  ground: {address: 10.77.5.13, interface: eth0, namespace: adcs-4w-ground}
  wheels: {address: 10.77.5.14, interface: eth0, namespace: adcs-4w-wheels, guest: uml}
discovery:
  mode: server                  # server: Fast DDS Discovery Server; static: unicast peers
  servers:                      # the first is the primary, the others backups
    - {host: ground, port: 11811}
    - {host: sim, port: 11811}
place:
  plant_sim: sim
  controller: flight
  monitor: ground
  wheel_bridge: wheels          # both in the guest: vcan0 is its kernel's
  wheel_emulator: wheels
clocks:
  synchronised: false           # no chrony/linuxptp: one-way hops across hosts are not comparable
# Plain: Fast DDS 2.9.1's Discovery Server cannot authenticate its clients, so a server rig
# cannot be secure (security: on is refused). For DDS Security across hosts use static peers
# (three_hosts_static.yaml: on by default). deploy/security/README.md, "Across hosts".
security: off
