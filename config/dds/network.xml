<?xml version="1.0" encoding="UTF-8"?>
<!-- Opens poise's telemetry to the robot's network: Cyclone picks the best interface (or name
     one below), discovery by multicast. Select it with
       POISE_DDS_CONFIG=/path/to/config/dds/network.xml poised ...
     or `telemetry.dds_config: dds/network.xml` in the controller's YAML. Telemetry is
     publish-only, but anyone on that network can read it. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <!-- Replace with e.g. <NetworkInterface name="eth0"/> to choose the interface. -->
        <NetworkInterface autodetermine="true"/>
      </Interfaces>
      <AllowMulticast>default</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
    </Discovery>
    <Internal>
      <SocketReceiveBufferSize min="default" max="4MB"/>
    </Internal>
    <Sizing>
      <!-- Received messages are kept in receive buffers of this size, each receive thread
           taking a new one once the last is too full for a message of ReceiveBufferChunkSize
           (128 KiB, the default: more than any UDP datagram), while the last is still in use.
           Cyclone's default 1 MiB needs a free 1 MiB in poised's locked, never-trimmed heap at
           each turn: the heap grew a 1 MiB step every hundred or so monitors discovered and
           lost (docs/faults.md, the soak); buffers of 256 KiB are taken from the room the heap
           has. -->
      <ReceiveBufferSize>256KiB</ReceiveBufferSize>
    </Sizing>
  </Domain>
</CycloneDDS>
