<?xml version="1.0" encoding="UTF-8"?>
<!--
  CORT shared-memory-only Fast DDS profile: every participant on this host talks through
  /dev/shm, and no process opens a network socket (deploy/dds/README.md).

    export FASTRTPS_DEFAULT_PROFILES_FILE=deploy/dds/shm.xml

  - One transport, SHM. Discovery uses its locators too (Fast DDS's SHM transport emulates the
    discovery multicast inside /dev/shm), so nothing is sent on any interface, loopback
    included, and processes on other hosts never see these participants.
  - segment_size 8 MiB: each participant's receive segment. Fast DDS's default (512 KiB) is
    enough for detections and tracks (a few KB a message) but slow for large messages: cort-ping
    with 20000 boxes (about 1 MB) at 10 Hz took 12.7-16.4 ms at p50 with 512 KiB, 2.4-2.5 ms with
    4 MiB; a raw 1280x720 bgr8 image (cort/images, 2.76 MB) 32-42 ms with 512 KiB, about 2 ms
    with 8 MiB, which holds it with a few in flight. Each segment is a file of that size in
    /dev/shm, allocated in full: 8 MiB per participant (a container's /dev/shm is often 64 MB:
    docker run --shm-size).
  - A process that is killed (SIGKILL) leaves its fastrtps_* files in /dev/shm; CORT processes
    remove theirs on SIGINT/SIGTERM. `fastdds shm clean` removes leftovers.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors>
    <transport_descriptor>
      <transport_id>cort_shm</transport_id>
      <type>SHM</type>
      <segment_size>8388608</segment_size>
    </transport_descriptor>
  </transport_descriptors>

  <participant profile_name="cort_shm" is_default_profile="true">
    <rtps>
      <userTransports>
        <transport_id>cort_shm</transport_id>
      </userTransports>
      <useBuiltinTransports>false</useBuiltinTransports>
    </rtps>
  </participant>
</profiles>
