#!/usr/bin/env python3
"""deploy/rigs/rig.py — the rig file: which host each process runs on (deploy/rigs/README.md).

  rig.py check FILE                      validate; print the placement and the security
  rig.py pki FILE PKI HOST OUT           copy into OUT what HOST's processes need of the PKI
                                         make-pki.sh made in PKI: the CA certificate, the
                                         governance, and only the roles placed on HOST (no
                                         other role's private key, not the CA's)
  rig.py shell FILE [--satellites N]     bash assignments for deploy/hil (namespaces, profiles)
  rig.py qos FILE BASE_QOS OUT [--satellites N]
                                         BASE_QOS plus one participant profile per rig process
  rig.py satellites FILE                 the rig file's `satellites:` (1 when absent)

With N satellites (the rig file's `satellites:`, or --satellites N, which overrides it), every
pair process placed (plant_sim, controller, controller_standby) is N processes NAME_1..NAME_N on
its host, each with its own participant profile (and, with static peers, its own port).
  rig.py up FILE --owner PID             create the test network (namespaces, veth, bridge)
  rig.py counters FILE OUT [HOST=EMU ...] each host link's packet counters (and the link
                                         emulator's, from the file EMU it wrote), as JSON
  rig.py impair FILE HOST SPEC|clear     impair HOST's link each way: SPEC is loss=N%,
                                         delay=T, jitter=T, dup=P%, reorder=P%, seed=N;
                                         delay .. reorder print the link emulator's
                                         arguments, one a line (deploy/hil runs it);
                                         --check: validate HOST and SPEC only
  rig.py link FILE HOST up|down          HOST's link up or down (a partition)
  rig.py guest FILE                      a user-mode Linux guest host: bash assignments
  rig.py down FILE [--owner PID]         kill what runs in it and remove it (with --owner:
                                         not while another live run holds it)
  rig.py clean [--all]                   remove what killed runs left (--all: every rig's)

A namespaced rig's network exists only inside its namespaces: one "switch" namespace holds a
Linux bridge, and each host namespace has one veth into it with the host's address. Nothing is
routed to the root namespace, so nothing leaves those namespaces. Every `up` records its owner
in /run/adcs-hil/rigs/<name>.json; a later `up` or `clean` removes a rig whose owner is dead.
Errors name the file and the key, and exit 1 (a usage error of deploy/hil).
"""
import decimal
import ipaddress
import json
import os
import re
import signal
import subprocess
import sys
import time

import yaml

STATE_DIR = "/run/adcs-hil/rigs"
PROCESSES = ("plant_sim", "controller", "controller_standby", "monitor", "wheel_bridge",
             "wheel_emulator")
# The GUID prefix `fastdds discovery -i N` gives its server (Fast DDS 2.9: "DS" 0x00+N "_EPROSIMA").
SERVER_PREFIX = "44.53.{:02x}.5f.45.50.52.4f.53.49.4d.41"
# Static peers: process i of the rig listens for discovery on this port + i.
STATIC_PORT_BASE = 7800
# The nftables table of a host's link impairment (rig.py impair), in the host's namespace.
IMPAIR_TABLE = "adcs_link"
# A host that is a guest (hosts.NAME.guest): uml, a user-mode Linux kernel whose network
# interface is a TAP device in the host's namespace (deploy/rigs/README.md, "The wheel host").
GUESTS = ("uml",)
# What a guest runs: the wheel chain only (vcan exists only in the guest's kernel here).
GUEST_PROCESSES = ("wheel_bridge", "wheel_emulator")
# In a guest host's namespace: the TAP device of the guest's eth0 and the bridge joining it to
# the host's link (its veth into the switch).
GUEST_TAP, GUEST_BRIDGE = "uml0", "br0"


class RigError(Exception):
    pass


def fail(path, key, why):
    raise RigError(f"rig file '{path}': {key}: {why}")


def load(path):
    """The validated rig: dict with name, subnet, hosts, discovery, place, clocks."""
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except OSError as e:
        raise RigError(f"rig file '{path}': cannot read it: {e.strerror}")
    except yaml.YAMLError as e:
        raise RigError(f"rig file '{path}': not YAML: {e}")
    if not isinstance(doc, dict):
        fail(path, "(top level)", "expected a mapping")
    known = {"name", "network", "hosts", "discovery", "place", "clocks", "security", "satellites"}
    for key in doc:
        if key not in known:
            fail(path, key, f"unknown key (known: {', '.join(sorted(known))})")
    name = doc.get("name")
    if not isinstance(name, str) or not re.fullmatch(r"[a-z][a-z0-9_]{0,15}", name):
        fail(path, "name", "1..16 of [a-z0-9_], starting with a letter")

    network = doc.get("network") or {}
    subnet = None
    if "subnet" in network:
        try:
            subnet = ipaddress.ip_network(str(network["subnet"]))
        except ValueError as e:
            fail(path, "network.subnet", str(e))
        if not subnet.is_private:
            fail(path, "network.subnet", f"{subnet} is not a private range")
    switch_ns = network.get("switch_namespace")

    hosts_doc = doc.get("hosts")
    if not isinstance(hosts_doc, dict) or not hosts_doc:
        fail(path, "hosts", "expected a mapping of host names")
    hosts = {}
    namespaced = set()
    for hname, h in hosts_doc.items():
        key = f"hosts.{hname}"
        if not re.fullmatch(r"[a-z][a-z0-9_]{0,11}", str(hname)):
            fail(path, key, "a host name is 1..12 of [a-z0-9_], starting with a letter")
        if not isinstance(h, dict):
            fail(path, key, "expected address, interface and (for tests) namespace")
        for k in h:
            if k not in ("address", "interface", "namespace", "guest"):
                fail(path, f"{key}.{k}", "unknown key (address, interface, namespace, guest)")
        try:
            addr = ipaddress.ip_address(str(h.get("address")))
        except ValueError:
            fail(path, f"{key}.address", f"not an IPv4 address: {h.get('address')!r}")
        if addr.version != 4:
            fail(path, f"{key}.address", "the rig uses UDPv4")
        iface = str(h.get("interface", "eth0"))
        if not re.fullmatch(r"[A-Za-z0-9_.-]{1,15}", iface):
            fail(path, f"{key}.interface", f"not an interface name: {iface!r}")
        ns = h.get("namespace")
        if ns is not None:
            ns = str(ns)
            if not re.fullmatch(r"adcs-[a-z0-9_-]{1,40}", ns):
                fail(path, f"{key}.namespace", "must start with 'adcs-' (so `deploy/hil clean` "
                     "can tell the rig's namespaces apart), then [a-z0-9_-]")
            namespaced.add(hname)
            if subnet is None:
                fail(path, "network.subnet", "a rig with namespaces needs its test subnet")
            if addr not in subnet or addr in (subnet.network_address, subnet.broadcast_address):
                fail(path, f"{key}.address", f"{addr} is not a host address of {subnet}")
        hosts[hname] = {"address": str(addr), "interface": iface, "namespace": ns,
                        "guest": check_guest(path, key, h, iface, ns)}
    if namespaced and namespaced != set(hosts):
        fail(path, "hosts", "either every host has a namespace (a test rig) or none (real hosts)")
    addrs = [h["address"] for h in hosts.values()]
    if len(set(addrs)) != len(addrs):
        fail(path, "hosts", "two hosts share an address")
    nss = [h["namespace"] for h in hosts.values() if h["namespace"]]
    if len(set(nss)) != len(nss):
        fail(path, "hosts", "two hosts share a namespace")
    if namespaced:
        switch_ns = str(switch_ns or f"adcs-{name.replace('_', '-')}-switch")
        if switch_ns in nss:
            fail(path, "network.switch_namespace", "is also a host's namespace")

    disc = doc.get("discovery") or {"mode": "server"}
    mode = disc.get("mode", "server")
    if mode not in ("server", "static"):
        fail(path, "discovery.mode", f"'{mode}': server (Fast DDS Discovery Server) or static "
             "(unicast peers, no server)")
    servers = []
    if mode == "server":
        sdoc = disc.get("servers")
        if not isinstance(sdoc, list) or not sdoc:
            fail(path, "discovery.servers", "a list of {host, port}: the first is the primary, "
                 "the others backups")
        for i, s in enumerate(sdoc):
            key = f"discovery.servers[{i}]"
            if not isinstance(s, dict) or s.get("host") not in hosts:
                fail(path, f"{key}.host", f"names no host of the rig ({', '.join(hosts)})")
            port = s.get("port", 11811)
            if not isinstance(port, int) or not 1024 <= port <= 65535:
                fail(path, f"{key}.port", f"{port!r}: 1024..65535")
            servers.append({"id": i, "host": s["host"], "port": port,
                            "prefix": SERVER_PREFIX.format(i)})
        if len({(s["host"], s["port"]) for s in servers}) != len(servers):
            fail(path, "discovery.servers", "two servers on one host and port")

    place_doc = doc.get("place")
    if not isinstance(place_doc, dict):
        fail(path, "place", "expected a mapping: process → host")
    place = {}
    for proc, hname in place_doc.items():
        if proc not in PROCESSES:
            fail(path, f"place.{proc}", f"unknown process (known: {', '.join(PROCESSES)})")
        if hname not in hosts:
            fail(path, f"place.{proc}", f"'{hname}' is no host of the rig ({', '.join(hosts)})")
        place[proc] = hname
    for proc in ("plant_sim", "controller"):
        if proc not in place:
            fail(path, f"place.{proc}", "missing: every rig places plant_sim and controller")

    clocks = doc.get("clocks") or {}
    for k in clocks:
        if k != "synchronised":
            fail(path, f"clocks.{k}", "unknown key (synchronised)")
    sync = clocks.get("synchronised", False)
    if not isinstance(sync, bool):
        fail(path, "clocks.synchronised", "true (chrony or linuxptp keep CLOCK_REALTIME "
             "in step on every host) or false")

    satellites = doc.get("satellites", 1)
    if not isinstance(satellites, int) or isinstance(satellites, bool) or not 1 <= satellites <= 64:
        fail(path, "satellites", f"{satellites!r}: an integer 1..64 (deploy/RIG.md, \"Many satellites\")")

    check_guest_placement(path, hosts, servers, place)
    security = check_security(path, doc, mode, place, servers)
    return {"satellites": satellites, "file": path, "name": name, "subnet": str(subnet) if subnet else None,
            "switch_namespace": switch_ns if namespaced else None, "hosts": hosts,
            "discovery": {"mode": mode, "servers": servers}, "place": place,
            "clocks": {"synchronised": sync}, "security": security}


# Why a Discovery Server rig cannot be secure (deploy/security/README.md, "Across hosts"): in
# Fast DDS 2.9.1 only PDPSimple hands a discovered participant to the SecurityManager
# (discovered_participant, which starts the PKI-DH handshake); PDPClient and PDPServer never do
# (their security code is commented out), so no client is ever authenticated and no protected
# endpoint matches. Secure Discovery Server came with Fast DDS 2.10.0 (eProsima/Fast-DDS#3283).
DS_INSECURE = ("Fast DDS 2.9.1's Discovery Server cannot authenticate its clients (secure "
               "Discovery Server came with Fast DDS 2.10; deploy/security/README.md, \"Across "
               "hosts\")")


def check_security(path, doc, mode, place, servers):
    """security: {on, why}. The key is on or off; without it, on when the rig places processes
    (or servers) on more than one host and discovers by static peers. A Discovery Server rig
    cannot be secure (DS_INSECURE): security: on is refused, and its default is off."""
    value = doc.get("security")
    hosts_used = set(place.values()) | {s["host"] for s in servers}
    if value is None:
        if len(hosts_used) <= 1:
            return {"on": False, "why": "default: the rig's processes share one host"}
        if mode == "server":
            return {"on": False, "warn": True,
                    "why": "default across hosts, but off: " + DS_INSECURE +
                    "; for a secure rig use discovery: {mode: static}"}
        return {"on": True, "why": f"default: the rig spans {len(hosts_used)} hosts"}
    # YAML 1.1 reads a bare on/off as true/false.
    if value in (True, "on"):
        if mode == "server":
            fail(path, "security", "on with discovery mode server: " + DS_INSECURE +
                 ": use discovery: {mode: static} for a secure rig, or security: off")
        return {"on": True, "why": "security: on in the rig file"}
    if value in (False, "off"):
        return {"on": False, "why": "security: off in the rig file"}
    fail(path, "security", f"{value!r}: on (DDS Security: each process with its role's identity "
         "and permissions) or off")


def check_guest(path, key, h, iface, ns):
    """hosts.NAME.guest: None or 'uml' (a user-mode Linux guest on the host's namespace)."""
    guest = h.get("guest")
    if guest is None:
        return None
    if guest not in GUESTS:
        fail(path, f"{key}.guest", f"{guest!r}: the only guest is uml (user-mode Linux, "
             "whose kernel has the vcan the wheel chain needs)")
    if ns is None:
        fail(path, f"{key}.guest", "a guest runs in a test rig's namespace: give the host a "
             "namespace (real machines run their own kernel)")
    if iface in (GUEST_TAP, GUEST_BRIDGE):
        fail(path, f"{key}.interface", f"'{iface}' is the guest's own device in the namespace "
             f"({GUEST_TAP}, {GUEST_BRIDGE}): name the link otherwise")
    return guest


def check_guest_placement(path, hosts, servers, place):
    """A guest runs the wheel chain and nothing else; bridge and emulator share its vcan0."""
    guests = [n for n, h in hosts.items() if h["guest"]]
    if len(guests) > 1:
        fail(path, "hosts", f"at most one guest host ({', '.join(guests)} are guests)")
    for proc, hname in place.items():
        if hosts[hname]["guest"] and proc not in GUEST_PROCESSES:
            fail(path, f"place.{proc}", f"host '{hname}' is a {hosts[hname]['guest']} guest: "
                 f"only {' and '.join(GUEST_PROCESSES)} run there")
    for s in servers:
        if hosts[s["host"]]["guest"]:
            fail(path, f"discovery.servers[{s['id']}].host", f"host '{s['host']}' is a "
                 f"{hosts[s['host']]['guest']} guest: only the wheel chain runs there")
    bridge, emulator = place.get("wheel_bridge"), place.get("wheel_emulator")
    if emulator is not None and emulator != bridge:
        fail(path, "place.wheel_emulator", f"'{emulator}': must be wheel_bridge's host "
             f"({bridge or 'none placed'}): the CAN bus (vcan0) is one kernel's")
    if bridge is not None and hosts[bridge]["namespace"] and not hosts[bridge]["guest"]:
        fail(path, "place.wheel_bridge", f"host '{bridge}' is a namespace of this machine's "
             "kernel (no vcan here): a namespaced rig runs the wheel chain in a guest "
             f"(hosts.{bridge}.guest: uml)")


def guest_host(rig):
    """The rig's guest host name, or None."""
    return next((n for n, h in rig["hosts"].items() if h["guest"]), None)


def guest_mac(address):
    """The guest's eth0 MAC: locally administered, from its IPv4 address (02:00:a:b:c:d)."""
    return "02:00:" + ":".join(f"{int(b):02x}" for b in address.split("."))


def guest_shell(rig):
    """bash assignments for deploy/hil: the guest host, its namespace, address, TAP and MAC."""
    q = lambda s: "'" + str(s).replace("'", "'\\''") + "'"
    g = guest_host(rig)
    if g is None:
        return "rig_guest_host=''"
    h = rig["hosts"][g]
    prefix = ipaddress.ip_network(rig["subnet"]).prefixlen
    return "\n".join([f"rig_guest_host={q(g)}", f"rig_guest={q(h['guest'])}",
                      f"rig_guest_ns={q(h['namespace'])}",
                      f"rig_guest_addr={q(h['address'] + '/' + str(prefix))}",
                      f"rig_guest_tap={q(GUEST_TAP)}", f"rig_guest_mac={q(guest_mac(h['address']))}"])


def guest_link(rig, h):
    """A guest host's namespace: no address of its own; its veth (the host's link) and the
    guest's TAP device on one bridge, so the guest's eth0 (the TAP's other end, in the
    user-mode Linux kernel) carries the host's address on the rig's switch and nowhere else."""
    ns = h["namespace"]
    ip("-n", ns, "tuntap", "add", GUEST_TAP, "mode", "tap")
    ip("-n", ns, "link", "add", GUEST_BRIDGE, "type", "bridge")
    for dev in (h["interface"], GUEST_TAP):
        ip("-n", ns, "link", "set", dev, "master", GUEST_BRIDGE)
        ip("-n", ns, "link", "set", dev, "up")
    ip("-n", ns, "link", "set", GUEST_BRIDGE, "up")


# The rig processes that are DDS participants, each with the role of its own name
# (deploy/security/make-pki.sh); wheel_emulator speaks CAN only.
SECURE_PROCESSES = ("plant_sim", "controller", "controller_standby", "monitor", "wheel_bridge")


def host_pki(rig, pki, hname, out):
    """Copies into OUT the files of make-pki.sh's layout that HOST's processes read:
    ca/cert.pem, governance.p7s and ROLE/{cert.pem,key.pem,permissions.p7s} for each role placed
    on HOST. Nothing else: the CA's key and the other roles' keys stay off the host. Returns
    what it copied, one file a line."""
    host(rig, hname)
    roles = [p for p in SECURE_PROCESSES if rig["place"].get(p) == hname]
    files = ["ca/cert.pem", "governance.p7s"] + [f"{r}/{f}" for r in roles
                                                  for f in ("cert.pem", "key.pem", "permissions.p7s")]
    for f in files:
        if not os.path.isfile(os.path.join(pki, f)):
            raise RigError(f"PKI '{pki}': {f}: missing (deploy/security/make-pki.sh {pki} makes it)")
    copied = []
    for f in files:
        dst = os.path.join(out, f)
        os.makedirs(os.path.dirname(dst), mode=0o755, exist_ok=True)
        with open(os.path.join(pki, f), "rb") as src:
            data = src.read()
        # Private keys readable by their owner only, as make-pki.sh leaves them.
        fd = os.open(dst, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600 if f.endswith("key.pem") else 0o644)
        with os.fdopen(fd, "wb") as d:
            d.write(data)
        copied.append(dst)
    return copied


def placement(rig, proc):
    """'sim (10.77.3.11, namespace adcs-3h-sim)'"""
    hname = rig["place"][proc]
    h = rig["hosts"][hname]
    return f"{hname} ({h['address']}{', namespace ' + h['namespace'] if h['namespace'] else ''})"


def profile_name(proc):
    return f"adcs_rig_{proc}"


# The processes of one satellite's pair: N of each with N satellites (NAME_K, on NAME's host).
PAIR_PROCESSES = ("plant_sim", "controller", "controller_standby")


def rig_processes(rig):
    """(process, its placed name) of every process the rig runs, sorted: with N > 1 satellites
    each pair process NAME is NAME_1..NAME_N."""
    n = rig["satellites"]
    out = []
    for proc in sorted(rig["place"]):
        if n > 1 and proc in PAIR_PROCESSES:
            out += [(f"{proc}_{k}", proc) for k in range(1, n + 1)]
        else:
            out.append((proc, proc))
    return out


def participant_profiles(rig):
    """(transport descriptors, participant profiles) XML text: one profile per placed process."""
    descriptors, participants = [], []
    procs = [name for name, _ in rig_processes(rig)]
    placed = dict(rig_processes(rig))  # NAME_K -> NAME
    for hname, h in rig["hosts"].items():
        descriptors.append(f"""      <transport_descriptor>
        <transport_id>adcs_rig_udp_{hname}</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>{h['address']}</address></interfaceWhiteList>
        <non_blocking_send>true</non_blocking_send>
      </transport_descriptor>""")
    for i, proc in enumerate(procs):
        h = rig["hosts"][rig["place"][placed[proc]]]
        if rig["discovery"]["mode"] == "server":
            remotes = "\n".join(f"""              <RemoteServer prefix="{s['prefix']}">
                <metatrafficUnicastLocatorList>
                  <locator><udpv4><address>{rig['hosts'][s['host']]['address']}</address><port>{s['port']}</port></udpv4></locator>
                </metatrafficUnicastLocatorList>
              </RemoteServer>""" for s in rig["discovery"]["servers"])
            # A client pings its servers until they answer: every 100 ms, not Fast DDS's 450 ms,
            # as the servers start with the rig (deploy/bench/rig-hosts.sh: launch to loop).
            builtin = f"""          <discovery_config>
            <discoveryProtocol>CLIENT</discoveryProtocol>
            <discoveryServersList>
{remotes}
            </discoveryServersList>
            <clientAnnouncementPeriod><sec>0</sec><nanosec>100000000</nanosec></clientAnnouncementPeriod>
          </discovery_config>"""
        else:  # static: a fixed discovery port per process, every other one as initial peer
            peers = "\n".join(
                f"            <locator><udpv4><address>{rig['hosts'][rig['place'][placed[p]]]['address']}"
                f"</address><port>{STATIC_PORT_BASE + j}</port></udpv4></locator>"
                for j, p in enumerate(procs) if p != proc)
            builtin = f"""          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>{h['address']}</address><port>{STATIC_PORT_BASE + i}</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
{peers}
          </initialPeersList>"""
        # Shared memory as well: Fast DDS uses it only towards participants of the same host
        # (its host id hashes the host's IPv4 addresses, which differ per namespace).
        participants.append(f"""    <participant profile_name="{profile_name(proc)}">
      <rtps>
        <userTransports>
          <transport_id>adcs_rig_udp_{rig['place'][placed[proc]]}</transport_id>
          <transport_id>adcs_shm_t</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
{builtin}
        </builtin>
      </rtps>
    </participant>""")
    if rig["discovery"]["mode"] == "server":
        # The servers' own profile (fast-discovery-server -x adcs_rig_discovery@FILE, with -i, -l,
        # -p and -b on its command line): its routine runs every 100 ms, as its clients ping.
        participants.append("""    <participant profile_name="adcs_rig_discovery">
      <rtps>
        <builtin>
          <discovery_config>
            <discoveryProtocol>BACKUP</discoveryProtocol>
            <clientAnnouncementPeriod><sec>0</sec><nanosec>100000000</nanosec></clientAnnouncementPeriod>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>""")
    return "\n".join(descriptors), "\n".join(participants)


def write_qos(rig, base, out):
    """BASE's profiles plus the rig's: every process loads one file, as on one host."""
    with open(base) as f:
        text = f.read()
    descriptors, participants = participant_profiles(rig)
    for tag in ("</transport_descriptors>", "</profiles>"):
        if text.count(tag) != 1:
            raise RigError(f"QoS file '{base}': expected one {tag}")
    note = (f"\n<!-- {out}: written by deploy/rigs/rig.py from {base} and the rig file "
            f"{rig['file']} (its participant profiles adcs_rig_*). -->\n")
    text = text.replace("</transport_descriptors>", descriptors + "\n    </transport_descriptors>")
    text = text.replace("  </profiles>", participants + "\n  </profiles>")
    text = text.replace("<dds ", note + "<dds ", 1)
    with open(out, "w") as f:
        f.write(text)


def shell(rig):
    """bash assignments for deploy/hil: rig_ns[proc], rig_profile[proc], rig_server_* arrays."""
    q = lambda s: "'" + str(s).replace("'", "'\\''") + "'"
    lines = [f"rig_name={q(rig['name'])}",
             f"rig_switch_ns={q(rig['switch_namespace'] or '')}",
             f"rig_namespaced={1 if rig['switch_namespace'] else 0}",
             f"rig_clock_sync={1 if rig['clocks']['synchronised'] else 0}",
             f"rig_security={'on' if rig['security']['on'] else 'off'}",
             f"rig_security_why={q(rig['security']['why'])}",
             f"rig_security_warn={1 if rig['security'].get('warn') else 0}",
             f"rig_discovery_mode={q(rig['discovery']['mode'])}",
             f"rig_ds_insecure={q(DS_INSECURE)}",
             f"rig_satellites={rig['satellites']}",
             "declare -gA rig_ns=() rig_profile=() rig_host=()"]
    # Each placed process; with N satellites also each pair's NAME_K (on NAME's host).
    names = dict(rig_processes(rig))
    names.update({proc: proc for proc in rig["place"]})
    for name, proc in names.items():
        hname = rig["place"][proc]
        lines.append(f"rig_ns[{name}]={q(rig['hosts'][hname]['namespace'] or '')}")
        lines.append(f"rig_profile[{name}]={q(profile_name(name))}")
        lines.append(f"rig_host[{name}]={q(hname)}")
    lines.append("rig_servers=()")
    for s in rig["discovery"]["servers"]:
        h = rig["hosts"][s["host"]]
        lines.append(f"rig_servers+=({q(s['id'])})")
        lines.append(f"rig_ns[discovery_{s['id']}]={q(h['namespace'] or '')}")
        lines.append(f"rig_host[discovery_{s['id']}]={q(s['host'])}")
        lines.append(f"rig_server_addr[{s['id']}]={q(h['address'])}; "
                     f"rig_server_port[{s['id']}]={q(s['port'])}")
    return "\n".join(["declare -gA rig_server_addr=() rig_server_port=()"] + lines)


# --- the test network --------------------------------------------------------------------

def ip(*args, check=True, stdin=None):
    r = subprocess.run(["ip", *args], capture_output=True, text=True, input=stdin)
    if check and r.returncode != 0:
        raise RigError(f"ip {' '.join(args)}: {r.stderr.strip()}")
    return r


def existing_namespaces():
    r = ip("netns", "list", check=False)
    return {line.split()[0] for line in r.stdout.splitlines() if line.strip()}


def rig_namespaces(rig):
    return [h["namespace"] for h in rig["hosts"].values()] + [rig["switch_namespace"]]


def kill_inside(namespaces):
    """SIGTERM, then SIGKILL after 3 s, every process in these namespaces."""
    for sig, wait_s in ((signal.SIGTERM, 3.0), (signal.SIGKILL, 1.0)):
        pids = set()
        for ns in namespaces:
            r = ip("netns", "pids", ns, check=False)
            pids |= {int(p) for p in r.stdout.split() if p.isdigit()}
        if not pids:
            return
        for pid in pids:
            try:
                os.kill(pid, sig)
            except ProcessLookupError:
                pass
        deadline = time.monotonic() + wait_s
        while time.monotonic() < deadline:
            if not any(os.path.exists(f"/proc/{p}") for p in pids):
                return
            time.sleep(0.05)


def remove(namespaces):
    present = existing_namespaces()
    gone = [ns for ns in namespaces if ns in present]
    kill_inside(gone)
    for ns in gone:
        ip("netns", "del", ns, check=False)
    return gone


def state_path(name):
    return os.path.join(STATE_DIR, f"{name}.json")


def alive(pid):
    try:
        os.kill(pid, 0)
        return True
    except ProcessLookupError:
        return False
    except PermissionError:
        return True


def clean_state(path, force=False):
    """Removes the rig a state file records when its owner is dead (or force). Returns a note."""
    try:
        with open(path) as f:
            st = json.load(f)
    except (OSError, ValueError):
        os.unlink(path)
        return None
    if alive(st.get("owner", -1)) and not force:
        return None
    gone = remove(st.get("namespaces", []))
    os.unlink(path)
    return f"rig '{st.get('name')}' of dead run {st.get('owner')}: removed {', '.join(gone) or 'nothing'}"


def up(rig, owner):
    if not rig["switch_namespace"]:
        raise RigError(f"rig file '{rig['file']}': its hosts have no namespace: it describes real "
                       "machines (deploy/hil units --rig FILE --host NAME)")
    os.makedirs(STATE_DIR, exist_ok=True)
    sp = state_path(rig["name"])
    if os.path.exists(sp):
        note = clean_state(sp)
        if note:
            print(f"hil: cleaned a leftover: {note}", file=sys.stderr)
        elif os.path.exists(sp):
            with open(sp) as f:
                st = json.load(f)
            raise RigError(f"rig '{rig['name']}' is in use by the run of pid {st['owner']} "
                           "(stop it, or use another rig name)")
    # Namespaces of this rig with no live owner (a run killed before it wrote its state).
    left = remove(rig_namespaces(rig))
    if left:
        print(f"hil: cleaned a leftover: rig '{rig['name']}' namespaces {', '.join(left)}",
              file=sys.stderr)
    with open(sp, "w") as f:  # first, so that a failure below is cleaned too
        json.dump({"name": rig["name"], "owner": owner, "namespaces": rig_namespaces(rig),
                   "file": os.path.abspath(rig["file"])}, f)
    sw = rig["switch_namespace"]
    prefix = ipaddress.ip_network(rig["subnet"]).prefixlen
    ip("netns", "add", sw)
    ip("-n", sw, "link", "set", "lo", "up")
    ip("-n", sw, "link", "add", "br0", "type", "bridge")
    ip("-n", sw, "link", "set", "br0", "up")
    for i, (hname, h) in enumerate(rig["hosts"].items()):
        ns = h["namespace"]
        ip("netns", "add", ns)
        ip("-n", ns, "link", "set", "lo", "up")
        port = f"p{i}-{hname}"[:15]
        ip("-n", sw, "link", "add", port, "type", "veth", "peer", "name", h["interface"],
           "netns", ns)
        ip("-n", sw, "link", "set", port, "master", "br0")
        ip("-n", sw, "link", "set", port, "up")
        if h["guest"]:
            guest_link(rig, h)
            continue
        ip("-n", ns, "addr", "add", f"{h['address']}/{prefix}", "dev", h["interface"])
        ip("-n", ns, "link", "set", h["interface"], "up")


def counters(rig, emulators=()):
    """{host: {interface, rx/tx packets, bytes, dropped}} of each host's link, from the kernel;
    emulators: (HOST, FILE) pairs, the counters adcs_link_emulator wrote for HOST's link,
    added as "emulator" with its directions named from_host and to_host."""
    out = {}
    for hname, h in rig["hosts"].items():
        r = ip("-n", h["namespace"], "-s", "-j", "link", "show", h["interface"], check=False)
        try:
            stats = json.loads(r.stdout)[0]["stats64"]
        except (ValueError, IndexError, KeyError):
            continue
        out[hname] = {"interface": h["interface"], "address": h["address"],
                      "rx_packets": stats["rx"]["packets"], "tx_packets": stats["tx"]["packets"],
                      "rx_bytes": stats["rx"]["bytes"], "tx_bytes": stats["tx"]["bytes"],
                      "rx_dropped": stats["rx"]["dropped"], "tx_dropped": stats["tx"]["dropped"]}
    for hname, drops in impaired_drops(rig).items():
        if hname in out:
            out[hname]["impairment_dropped"] = drops
    for hname, path in emulators:
        try:
            with open(path) as f:
                emu = json.load(f)
        except (OSError, ValueError) as e:
            emu = {"missing": f"{path}: {e}"}
        else:  # --port-a is the host's port
            emu["from_host"], emu["to_host"] = emu.pop("a_to_b"), emu.pop("b_to_a")
        out.setdefault(hname, {})["emulator"] = emu
    return out


def host(rig, hname):
    if hname not in rig["hosts"]:
        raise RigError(f"rig '{rig['name']}' has no host '{hname}' ({', '.join(rig['hosts'])})")
    return rig["hosts"][hname]


# An impairment SPEC: comma-separated items, each at most once (deploy/rigs/README.md).
IMPAIRMENT_ITEMS = "loss=N%, delay=T, jitter=T, dup=P%, reorder=P%, seed=N (T: 500us, 2ms)"
# What the link emulator does (delay, jitter, duplication, reordering): this kernel has no
# sch_netem, so adcs_link_emulator does it in user space; loss stays nftables'.
EMULATED = ("delay_us", "jitter_us", "dup_pct", "reorder_pct")


def parse_impairment(spec):
    """'loss=5%,delay=2ms,jitter=1ms' → {"loss_pct": 5, "delay_us": 2000, "jitter_us": 1000}."""
    out = {}
    for item in [s for s in spec.split(",") if s]:
        key, _, value = item.partition("=")
        field = {"loss": "loss_pct", "delay": "delay_us", "jitter": "jitter_us",
                 "dup": "dup_pct", "reorder": "reorder_pct", "seed": "seed"}.get(key)
        if field is None:
            raise RigError(f"impairment '{item}': unknown (known: {IMPAIRMENT_ITEMS})")
        if field in out:
            raise RigError(f"impairment '{spec}': {key} given twice")
        if key == "loss":
            m = re.fullmatch(r"(\d+)%", value)
            if not m or not 1 <= int(m.group(1)) <= 100:
                raise RigError(f"impairment '{item}': loss=N% with a whole N in 1..100")
            out[field] = int(m.group(1))
        elif key in ("delay", "jitter"):
            m = re.fullmatch(r"(\d+(?:\.\d+)?)(us|ms)", value)
            us = decimal.Decimal(m.group(1)) * (1000 if m.group(2) == "ms" else 1) if m else -1
            if not m or us != int(us) or not 0 <= us <= 10_000_000:
                raise RigError(f"impairment '{item}': {key}=T with T a whole number of µs "
                               "up to 10 s, in us or ms (500us, 2ms, 1.5ms)")
            out[field] = int(us)
        elif key in ("dup", "reorder"):
            m = re.fullmatch(r"(\d+(?:\.\d+)?)%", value)
            if not m or not 0 < float(m.group(1)) <= 100:
                raise RigError(f"impairment '{item}': {key}=P% with P in (0, 100]")
            out[field] = float(m.group(1))
        else:
            if not re.fullmatch(r"\d{1,18}", value):
                raise RigError(f"impairment '{item}': seed=N with N a whole number")
            out[field] = int(value)
    if not out:
        raise RigError(f"impairment '{spec}': empty (known: {IMPAIRMENT_ITEMS})")
    delay, jitter = out.get("delay_us", 0), out.get("jitter_us", 0)
    if jitter > delay:
        raise RigError(f"impairment '{spec}': jitter {jitter} µs is larger than delay {delay} µs "
                       "(each frame is delayed delay ± jitter)")
    if "reorder_pct" in out and delay == 0:
        raise RigError(f"impairment '{spec}': reorder needs a delay (the frames not reordered "
                       "get it)")
    if "seed" in out and not any(k in out for k in EMULATED):
        raise RigError(f"impairment '{spec}': seed is the link emulator's (delay, jitter, dup, "
                       "reorder)")
    return out


def emulator_ports(rig, hname):
    """(host's switch port, the emulator's end, the bridge's end) of HOST's link."""
    i = list(rig["hosts"]).index(hname)
    return f"p{i}-{hname}"[:15], f"e{i}-{hname}"[:15], f"b{i}-{hname}"[:15]


def impair(rig, hname, spec):
    """Both directions of HOST's link. Loss: each packet out of and into its interface is
    dropped with the given probability (nftables' numgen random, in the host's namespace).
    Delay, jitter, dup, reorder: the host's switch port leaves the bridge, and a veth pair in the
    switch namespace (one end on the bridge, one free) is made for adcs_link_emulator to forward
    between that port and the free end. Returns the emulator's arguments (none: no emulator),
    which the caller runs in the switch namespace (deploy/hil does, supervised); until then
    the host is cut off. 'clear' undoes both."""
    h = host(rig, hname)
    if not h["namespace"]:
        raise RigError(f"rig '{rig['name']}' describes real machines: their links cannot be "
                       "impaired from here")
    imp = parse_impairment(spec) if spec != "clear" else {}
    sw = rig["switch_namespace"]
    port, emu_end, bridge_end = emulator_ports(rig, hname)
    ip("netns", "exec", h["namespace"], "nft", "delete", "table", "inet", IMPAIR_TABLE,
       check=False)
    if ip("-n", sw, "link", "show", emu_end, check=False).returncode == 0:
        ip("-n", sw, "link", "del", emu_end)  # its peer goes with it
        ip("-n", sw, "link", "set", port, "master", "br0")
    if "loss_pct" in imp:
        dev, pct = h["interface"], imp["loss_pct"]
        rules = f"""table inet {IMPAIR_TABLE} {{
  chain egress {{ type filter hook output priority 0; oifname "{dev}" numgen random mod 100 < {pct} counter drop; }}
  chain ingress {{ type filter hook input priority 0; iifname "{dev}" numgen random mod 100 < {pct} counter drop; }}
}}
"""
        r = ip("netns", "exec", h["namespace"], "nft", "-f", "-", check=False, stdin=rules)
        if r.returncode != 0:
            raise RigError(f"impairment '{spec}' on {hname}'s link: nft: {r.stderr.strip()}")
    if not any(k in imp for k in EMULATED):
        return []
    ip("-n", sw, "link", "set", port, "nomaster")
    ip("-n", sw, "link", "add", emu_end, "type", "veth", "peer", "name", bridge_end)
    ip("-n", sw, "link", "set", bridge_end, "master", "br0")
    for dev in (bridge_end, emu_end):
        ip("-n", sw, "link", "set", dev, "up")
    return ["--port-a", port, "--port-b", emu_end,
            "--delay-us", str(imp.get("delay_us", 0)), "--jitter-us", str(imp.get("jitter_us", 0)),
            "--dup-pct", str(imp.get("dup_pct", 0)), "--reorder-pct", str(imp.get("reorder_pct", 0)),
            "--seed", str(imp.get("seed", 1))]


def impaired_drops(rig):
    """{host: packets dropped by its impairment} (nftables' counters)."""
    out = {}
    for hname, h in rig["hosts"].items():
        r = ip("netns", "exec", h["namespace"], "nft", "-j", "list", "table", "inet",
               IMPAIR_TABLE, check=False)
        if r.returncode != 0:
            continue
        drops = 0
        for item in json.loads(r.stdout).get("nftables", []):
            for e in item.get("rule", {}).get("expr", []):
                if "counter" in e:
                    drops += e["counter"]["packets"]
        out[hname] = drops
    return out


def link(rig, hname, state):
    """HOST's link down (a partition: nothing in or out) or up again."""
    if state not in ("up", "down"):
        raise RigError(f"link: 'up' or 'down', not '{state}'")
    h = host(rig, hname)
    ip("-n", h["namespace"], "link", "set", h["interface"], state)


def down(rig, owner=None):
    """Kills what runs in the rig's namespaces and removes them. With owner: only the rig that
    run made (a run refused because another live run uses the rig leaves that run alone)."""
    sp = state_path(rig["name"])
    if owner is not None and os.path.exists(sp):
        try:
            with open(sp) as f:
                holder = json.load(f).get("owner")
        except (OSError, ValueError):
            holder = None
        if holder not in (None, owner) and alive(holder):
            return []
    gone = remove(rig_namespaces(rig))
    sp = state_path(rig["name"])
    if os.path.exists(sp):
        os.unlink(sp)
    return gone


def clean(force):
    notes = []
    if os.path.isdir(STATE_DIR):
        for fn in sorted(os.listdir(STATE_DIR)):
            if fn.endswith(".json"):
                note = clean_state(os.path.join(STATE_DIR, fn), force)
                if note:
                    notes.append(note)
    return notes


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) >= 2 else 1
    cmd, args = argv[1], argv[2:]
    try:
        if cmd == "clean":
            notes = clean("--all" in args)
            for n in notes:
                print(f"hil: cleaned {n}")
            if not notes:
                print("hil: nothing to clean")
            return 0
        if not args:
            raise RigError(f"rig.py {cmd}: needs the rig file")
        rig = load(args[0])
        if "--satellites" in args:  # overrides the rig file's
            i = args.index("--satellites")
            n = args[i + 1] if i + 1 < len(args) else ""
            if not n.isdigit() or not 1 <= int(n) <= 64:
                raise RigError(f"--satellites '{n}': an integer 1..64")
            rig["satellites"] = int(n)
            del args[i:i + 2]
        if cmd == "satellites":
            print(rig["satellites"])
            return 0
        if cmd == "check":
            for proc, hname in rig["place"].items():
                print(f"{proc:14s} on {placement(rig, proc)}")
            sec = rig["security"]
            print(f"{'security':14s} {'on' if sec['on'] else 'off'} ({sec['why']})")
            return 0
        if cmd == "pki":
            for line in host_pki(rig, args[1], args[2], args[3]):
                print(line)
            return 0
        if cmd == "shell":
            print(shell(rig))
            return 0
        if cmd == "guest":
            print(guest_shell(rig))
            return 0
        if cmd == "qos":
            write_qos(rig, args[1], args[2])
            return 0
        if cmd == "up":
            owner = int(args[args.index("--owner") + 1]) if "--owner" in args else os.getppid()
            up(rig, owner)
            print(f"hil: rig {rig['name']}: " +
                  "; ".join(f"{p} on {placement(rig, p)}" for p in rig["place"]))
            return 0
        if cmd == "counters":
            emulators = [a.split("=", 1) for a in args[2:] if "=" in a]
            with open(args[1], "w") as f:
                json.dump(counters(rig, emulators), f, indent=2)
                f.write("\n")
            return 0
        if cmd == "impair" and "--check" in args:  # the host and SPEC only, nothing touched
            if not host(rig, args[1])["namespace"]:
                raise RigError(f"rig '{rig['name']}' describes real machines: their links "
                               "cannot be impaired from here")
            if args[2] != "clear":
                parse_impairment(args[2])
            return 0
        if cmd == "impair":
            for arg in impair(rig, args[1], args[2]):
                print(arg)
            return 0
        if cmd == "link":
            link(rig, args[1], args[2])
            return 0
        if cmd == "down":
            down(rig, int(args[args.index("--owner") + 1]) if "--owner" in args else None)
            return 0
        raise RigError(f"rig.py: unknown command '{cmd}'")
    except RigError as e:
        print(f"hil: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
