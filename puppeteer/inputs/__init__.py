"""Controller input: adapters that turn what devices send into ControlEvents, and the mapping
layer that turns events into face-state changes. Adapters know nothing about muscles; the
mapping layer knows nothing about devices."""
