# tests of hal/protocol
