# An example rig of real machines (deploy/rigs/README.md): no namespaces, so `deploy/hil run`
# refuses it; on each host, `deploy/hil units --rig deploy/rigs/lab.yaml --host NAME --out DIR`
# writes the systemd units of the processes placed there. Edit the addresses and interfaces to
# the lab's. The simulation PC and the ground station each run a discovery server.
name: lab
hosts:
  sim:    {address: 192.168.50.11, interface: enp3s0}
  flight: {address: 192.168.50.12, interface: eth0}
  ground: {address: 192.168.50.13, interface: enp1s0}
discovery:
  mode: server
  servers:
    - {host: ground, port: 11811}
    - {host: sim, port: 11811}
place:
  plant_sim: sim
  controller: flight
  monitor: ground
clocks:
  synchronised: true            # chrony on every host (the monitor then uses CLOCK_REALTIME ages)
# Plain: Fast DDS 2.9.1's Discovery Server cannot authenticate its clients, so a server rig
# cannot be secure (security: on is refused). For DDS Security across hosts use static peers
# (three_hosts_static.yaml: on by default). deploy/security/README.md, "Across hosts".
security: off
