# the hexsheet command
