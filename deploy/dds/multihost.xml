<?xml version="1.0" encoding="UTF-8"?>
<!--
  CORT multi-host Fast DDS profile: UDPv4 between hosts with 4 MB socket buffers, shared memory
  between the processes of one host (deploy/dds/README.md).

    export FASTRTPS_DEFAULT_PROFILES_FILE=deploy/dds/multihost.xml     (on every host)

  - UDPv4 with 4 MB send and receive buffers. With the OS default (about 208 KiB) a 1 MB message
    (cort/images) overflows the receive buffer and waits for RELIABLE repair: cort-ping with 20000 boxes (about
    1 MB) at 10 Hz took 28-29 ms at p50 over UDP with the default buffers, 3.0-5.3 ms with 4 MB
    (on loopback). Small messages are not affected. The kernel silently caps the sizes at
    net.core.wmem_max / net.core.rmem_max: on each host
        sysctl -w net.core.rmem_max=4194304 net.core.wmem_max=4194304
  - SHM with an 8 MiB segment (shm.xml says why: raw 1280x720 images) for the processes on
    the same host: Fast DDS picks it by itself for a peer on the same host, as with its default
    transports. Remove it (and its transport_id below) to send everything over UDP.
  - Discovery: Fast DDS's simple discovery, multicast 239.255.0.1 on the allowed interfaces. On
    networks without multicast (most clouds) list the hosts instead: uncomment initialPeersList
    below and put one locator per host, this one included (its address, no port).
  - Interfaces: by default every interface is used. To keep CORT on one network (say the
    camera LAN on 192.168.10.0/24), uncomment interfaceWhiteList and put this host's address on
    it; the file then differs per host. Keep 127.0.0.1 out: whitelisting an interface excludes
    the others, and SHM already serves this host.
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
    <transport_descriptor>
      <transport_id>cort_shm</transport_id>
      <type>SHM</type>
      <segment_size>8388608</segment_size>
    </transport_descriptor>
  </transport_descriptors>

  <participant profile_name="cort_multihost" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>cort_shm</transport_id>
        <transport_id>cort_udp</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
      <!--
      <builtin>
        <initialPeersList>
          <locator><udpv4><address>192.168.10.22</address></udpv4></locator>
          <locator><udpv4><address>192.168.10.23</address></udpv4></locator>
        </initialPeersList>
      </builtin>
      -->
    </rtps>
  </participant>
</profiles>
