# The rig of three_hosts.yaml with static unicast peers instead of a discovery server, for labs
# that want no server (deploy/rigs/README.md): each process listens for discovery on a fixed
# port of its host's address, and every other process is one of its initial peers. No multicast.
# DDS Security on (the default of a rig across hosts with static peers): each process
# authenticates with its role's identity from a PKI made for the run (<run>/security).
#   deploy/hil run --rig deploy/rigs/three_hosts_static.yaml --clock lockstep
name: three_static
network:
  subnet: 10.77.4.0/24          # exists only inside the namespaces below
hosts:
  sim:    {address: 10.77.4.11, interface: eth0, namespace: adcs-3s-sim}
  flight: {address: 10.77.4.12, interface: eth0, namespace: adcs-3s-flight}
  ground: {address: 10.77.4.13, interface: eth0, namespace: adcs-3s-ground}
discovery:
  mode: static
place:
  plant_sim: sim
  controller: flight
  monitor: ground
clocks:
  synchronised: false
