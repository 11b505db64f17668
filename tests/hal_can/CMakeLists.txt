# tests of hal/can
