# The fault campaign's rig across hosts (entries with `where: rig`): the three hosts of
# deploy/rigs/three_hosts.yaml under names of the campaign's own, so that a campaign and the
# netns tests (which use three_hosts.yaml) never share namespaces. deploy/rigs/README.md.
name: faults_rig
network: {subnet: 10.77.6.0/24}
hosts:
  sim:    {address: 10.77.6.11, namespace: adcs-fr-sim}
  flight: {address: 10.77.6.12, namespace: adcs-fr-flight}
  ground: {address: 10.77.6.13, namespace: adcs-fr-ground}
discovery: {servers: [{host: ground, port: 11811}]}
place: {plant_sim: sim, controller: flight, monitor: ground}
