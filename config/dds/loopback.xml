<?xml version="1.0" encoding="UTF-8"?>
<!-- poise's shipped Cyclone DDS configuration: telemetry stays on this machine.
     Only the loopback interface, no multicast (Linux's lo does not do it), unicast discovery
     of the other participants on 127.0.0.1. To open telemetry to the robot's network use
     network.xml instead (see docs/telemetry.md). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <!-- Unicast discovery probes every index up to this one: room for the controller,
           a few monitors and the tests. -->
      <MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Internal>
      <!-- A monitor that is descheduled for a moment must not lose 1 kHz samples to a full
           socket buffer. The kernel caps this at net.core.rmem_max. -->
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
