# A hot standby controller on a host of its own (deploy/RIG.md, "One owner per stream"): the
# plant on sim, the primary controller on flight, the standby on spare. When the primary or its
# host dies, the plant's command reader takes the standby's commands at the primary's deadline.
# Static unicast peers, so DDS Security is on (the default across hosts); each controller has
# its own role (controller, controller_standby).
#   deploy/hil run --rig deploy/rigs/three_hosts_standby.yaml --clock realtime --standby
name: three_standby
network:
  subnet: 10.77.80.0/24         # exists only inside the namespaces below
hosts:
  sim:    {address: 10.77.80.11, interface: eth0, namespace: adcs-sb-sim}
  flight: {address: 10.77.80.12, interface: eth0, namespace: adcs-sb-flight}
  spare:  {address: 10.77.80.13, interface: eth0, namespace: adcs-sb-spare}
discovery:
  mode: static
place:
  plant_sim: sim
  controller: flight
  controller_standby: spare
clocks:
  synchronised: false
