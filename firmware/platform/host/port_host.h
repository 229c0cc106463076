/*
 * port_host.h — what the host port (port_host.c) needs before port_init: the file descriptors
 * of the link. Everything else the application sees of the host is explore/port.h.
 */
#ifndef EXPLORE_HOST_PORT_HOST_H
#define EXPLORE_HOST_PORT_HOST_H

/// Name the link's descriptors (the same one for a tty, pty or socket; stdin and stdout for a
/// pipe). Both must be open; reads are made non-blocking by port_init. Call once, before
/// port_init.
void port_host_use(int read_fd, int write_fd);

/// Ask the firmware to stop cleanly: the next port_link_read ends it with
/// port_fault(PORT_FAULT_NONE, "signal"). Safe to call from a signal handler.
void port_host_request_stop(void);

#endif /* EXPLORE_HOST_PORT_HOST_H */
