/* SPDX-License-Identifier: GPL-3.0-or-later */
/*
 * monserver.h - the monitor's HTTP server: the page, the JSON API and the
 * Server-Sent Events stream of formats/monitor-api.md over a struct mon.
 *
 *     mon_server_open -> mon_server_tick ... (the caller's loop, about
 *     ten times a second) -> mon_server_close
 *
 * The caller's thread reads the file (mon_server_tick calls mon_update);
 * libmicrohttpd's threads answer requests from memory under one mutex, so
 * HDF5 is only ever called from the caller's thread.
 */
#ifndef DL_MONSERVER_H
#define DL_MONSERVER_H

#include <stdbool.h>
#include <stdint.h>
#include "../common/dl.h"
#include "monitor.h"

/* Limits on what clients may ask of the server (safe defaults). */
#define MON_MAX_CONNECTIONS 64      /* open connections; more are refused */
#define MON_MAX_STREAMS 16          /* of those, /api/events streams */
#define MON_CONNECTION_MEMORY 32768 /* per connection: headers larger get 431 */
#define MON_CONNECTION_TIMEOUT_S 30 /* idle (or never-reading) clients dropped */

struct mon_server;

/*
 * Parses a listen address "HOST:PORT" (an IPv4 address, "[IPv6]", or
 * "localhost"; PORT 0..65535, 0 = any free port) into a socket address.
 * Returns 0 / DL_EINVAL with the problem in err.
 */
struct sockaddr_storage;
int mon_parse_listen(const char *text, struct sockaddr_storage *sa, struct dl_err *err);

/* Starts serving m (owned by the caller, who keeps it until close) on
 * `listen`.  NULL with detail in err (address in use, bad address). */
struct mon_server *mon_server_open(struct mon *m, const char *listen, struct dl_err *err);

/* The port actually bound (the one asked for, or the free one picked). */
int mon_server_port(const struct mon_server *s);

/* Reads what the writer flushed (mon_update) and, when something came in
 * or a second has passed, pushes a status event to every stream.
 * Returns mon_update's result. */
int mon_server_tick(struct mon_server *s, struct dl_err *err);

/* Stops accepting, ends the streams, waits for the connection threads and
 * frees the server (not the mon).  Accepts NULL.  Cannot fail. */
void mon_server_close(struct mon_server *s);

#endif
