# Files of this layer, compiled into libeom.
