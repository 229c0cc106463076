# firmware/platform/host — placeholder.
