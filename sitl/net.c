// quadwind sitl: the sockets of the bridges (POSIX): a TCP listener or a UDP socket on a
// numeric address (127.0.0.1 unless told otherwise), waits that a signal can end, whole
// sends without SIGPIPE.
#include <arpa/inet.h>
#include <errno.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "sitl_internal.h"

volatile sig_atomic_t qws_stop;

void qws_note(const qws_options* o, const char* fmt, ...) {
  if (o->quiet) return;
  va_list ap;
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
}

void qws_addr_str(const struct sockaddr* a, char* out, size_t sz) {
  char host[INET6_ADDRSTRLEN] = "?";
  int port = 0;
  if (a->sa_family == AF_INET) {
    const struct sockaddr_in* s = (const struct sockaddr_in*)(const void*)a;
    inet_ntop(AF_INET, &s->sin_addr, host, sizeof host);
    port = ntohs(s->sin_port);
    snprintf(out, sz, "%s:%d", host, port);
  } else if (a->sa_family == AF_INET6) {
    const struct sockaddr_in6* s = (const struct sockaddr_in6*)(const void*)a;
    inet_ntop(AF_INET6, &s->sin6_addr, host, sizeof host);
    port = ntohs(s->sin6_port);
    snprintf(out, sz, "[%s]:%d", host, port);
  } else {
    snprintf(out, sz, "?");
  }
}

// a socket of type bound to address:port; fd or -1
static int bound(const char* address, int port, int type, char* err, size_t err_sz) {
  struct addrinfo hints, *res = NULL;
  memset(&hints, 0, sizeof hints);
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = type;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICHOST | AI_NUMERICSERV;
  char ps[16];
  snprintf(ps, sizeof ps, "%d", port);
  int g = getaddrinfo(address, ps, &hints, &res);
  if (g || !res) {
    qwio_set_err(err, err_sz, "--address %s: not a numeric IPv4 or IPv6 address (%s)", address,
                 gai_strerror(g));
    return -1;
  }
  int fd = socket(res->ai_family, res->ai_socktype, res->ai_protocol);
  if (fd < 0) {
    qwio_set_err(err, err_sz, "cannot open a socket: %s", strerror(errno));
    freeaddrinfo(res);
    return -1;
  }
  int yes = 1;
  if (type == SOCK_STREAM) setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  if (bind(fd, res->ai_addr, res->ai_addrlen) != 0) {
    qwio_set_err(err, err_sz, "cannot bind %s%s%s:%d (%s): %s", strchr(address, ':') ? "[" : "",
                 address, strchr(address, ':') ? "]" : "", port,
                 type == SOCK_STREAM ? "TCP" : "UDP", strerror(errno));
    close(fd);
    freeaddrinfo(res);
    return -1;
  }
  freeaddrinfo(res);
  return fd;
}

int qws_listen_tcp(const char* address, int port, char* err, size_t err_sz) {
  int fd = bound(address, port, SOCK_STREAM, err, err_sz);
  if (fd >= 0 && listen(fd, 4) != 0) {
    qwio_set_err(err, err_sz, "cannot listen on port %d: %s", port, strerror(errno));
    close(fd);
    return -1;
  }
  return fd;
}

int qws_bind_udp(const char* address, int port, char* err, size_t err_sz) {
  return bound(address, port, SOCK_DGRAM, err, err_sz);
}

int qws_wait(int fd, int fd2, double timeout_s, int* which) {
  struct pollfd p[2] = {{fd, POLLIN, 0}, {fd2, POLLIN, 0}};
  int np = fd2 >= 0 ? 2 : 1;
  double t_end = timeout_s >= 0.0 ? qwio_now_s() + timeout_s : 0.0;
  for (;;) {
    if (qws_stop) return -1;
    int ms = 200, last = 0;
    if (timeout_s >= 0.0) {
      double left = t_end - qwio_now_s();
      last = left <= 0.2;
      ms = left <= 0.0 ? 0 : (int)(left * 1000.0) + 1;
    }
    // at most 200 ms: a stop request that a signal set between the check and poll is seen
    if (ms > 200) ms = 200;
    int r = poll(p, (nfds_t)np, ms);
    if (r < 0 && errno != EINTR) return -1;
    if (r <= 0) {
      if (last && r == 0) return 0;
      continue;
    }
    for (int i = 0; i < np; i++)
      if (p[i].revents) {
        if (which) *which = i;
        return 1;
      }
  }
}

int qws_send_all(int fd, const void* buf, size_t n) {
  const char* p = buf;
  while (n > 0) {
    ssize_t w = send(fd, p, n, MSG_NOSIGNAL);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return -1;
    p += w;
    n -= (size_t)w;
  }
  return 0;
}
