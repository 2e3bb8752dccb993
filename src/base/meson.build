# The base layer: errors, number parsing, the growing string and the atomic
# file writer, under every other layer (none of it knows the drive).
base_src += files('base_error.c', 'base_sbuf.c', 'base_atomic.c')
