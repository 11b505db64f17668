# hal/protocol: codec generated from hal/excavator.dbc (filled in by the protocol work)
