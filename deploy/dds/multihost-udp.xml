<?xml version="1.0" encoding="UTF-8"?>
<!--
  CORT multi-host Fast DDS profile without shared memory: everything over UDPv4 with 4 MB socket
  buffers, between hosts and within one (deploy/dds/README.md).

    export FASTRTPS_DEFAULT_PROFILES_FILE=deploy/dds/multihost-udp.xml     (on every host)

  multihost.xml with its SHM transport removed. Use it where "hosts" share a /dev/shm but not a
  network: network namespaces or containers on one machine (/dev/shm is not per network
  namespace). Fast DDS would pick SHM for a peer whose segment it can open, and with
  multihost.xml two processes in different network namespaces of one machine could talk through
  /dev/shm while their network is down. With this file every sample crosses the network, as it
  would between machines: tests/integration/multihost_test.cpp runs tracker, solvers and
  replay/recorder in three network namespaces on it. Between real hosts it also works, and costs
  the shared memory within each host (about 75 us more per hop at p50 at 10 Hz on one host:
  deploy/dds/README.md).

  - UDPv4 with 4 MB send and receive buffers (multihost.xml says why; cap: net.core.rmem_max and
    net.core.wmem_max).
  - Discovery: Fast DDS's simple discovery, multicast 239.255.0.1 on every interface that has
    multicast (loopback has none by default). A host needs a route for it on the interface its
    peers are on (`ip route add 224.0.0.0/4 dev eth0`, or a default route there). For a
    discovery server instead, give every process ROS_DISCOVERY_SERVER=ADDR:PORT with this same
    file: Fast DDS then runs them as its clients (no multicast), and `fastdds discovery -i 0
    -l ADDR -p PORT` is the server (deploy/dds/README.md).
  - Interfaces: every interface by default, as in multihost.xml (uncomment interfaceWhiteList
    to keep CORT on one network; the file then differs per host).
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>cort_udp</transport_id>
      <type>UDPv4</type>
      <sendBufferSize>4194304</sendBufferSize>
      <receiveBufferSize>4194304</receiveBufferSize>
      <!--
      <interfaceWhiteList>
        <address>192.168.10.21</address>
      </interfaceWhiteList>
      -->
    </transport_descriptor>
  </transport_descriptors>

  <participant profile_name="cort_multihost_udp" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>cort_udp</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
