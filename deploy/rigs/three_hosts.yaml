# The rig on three hosts, played by network namespaces on this machine (deploy/rigs/README.md):
# the simulation PC runs plant_sim, the flight computer the controller, the ground station the
# monitor and the Fast DDS discovery server; the simulation PC runs a backup server. No
# multicast: every participant is a client of the servers, on UDPv4 bound to its host's address.
#   deploy/hil run --rig deploy/rigs/three_hosts.yaml --clock lockstep
name: three_hosts
network:
  subnet: 10.77.3.0/24          # exists only inside the namespaces below
hosts:
  sim:    {address: 10.77.3.11, interface: eth0, namespace: adcs-3h-sim}
  flight: {address: 10.77.3.12, interface: eth0, namespace: adcs-3h-flight}
  ground: {address: 10.77.3.13, interface: eth0, namespace: adcs-3h-ground}
discovery:
  mode: server                  # server: Fast DDS Discovery Server; static: unicast peers
  servers:                      # the first is the primary, the others backups
    - {host: ground, port: 11811}
    - {host: sim, port: 11811}
place:
  plant_sim: sim
  controller: flight
  monitor: ground
clocks:
  synchronised: false           # no chrony/linuxptp: one-way hops across hosts are not comparable
# Plain: Fast DDS 2.9.1's Discovery Server cannot authenticate its clients, so a server rig
# cannot be secure (security: on is refused). For DDS Security across hosts use static peers
# (three_hosts_static.yaml: on by default). deploy/security/README.md, "Across hosts".
security: off
