# hal/can: CAN bus backends (filled in by the bus work)
