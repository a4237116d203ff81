/* The anchor of an agent's cost: a process that creates one bare Cyclone DDS
 * participant, configured as the launcher configures agents
 * (deploy/launcher/cyclone_config.cpp, Role::kAgent: star discovery to one
 * peer, no multicast, ParticipantIndex none, small thread stacks, a
 * participant lease of 1 s), and nothing else: no topic, reader or writer.
 *
 *   build/bin/bare_participant [--runs N] [--idle-s S] [--lease-s L]
 *
 * This process claims a free DDS domain (the launcher's lock files,
 * /tmp/swarm-dds-domain-D.lock, taken from the top of the safe range down),
 * creates the peer there (the world's part: ParticipantIndex 0, port 7410 +
 * 250 D), then N times forks and execs itself as the agent (CYCLONEDDS_URI =
 * file:// of the agent's XML, as agents get it). Each agent reports its CPU
 * (user + system, all threads, RUSAGE_SELF: fork, exec, dynamic loading,
 * page faults and dds_create_participant) when dds_create_participant has
 * returned, the CPU spent inside that call, then its CPU per wall second
 * while it stays idle for S seconds with the peer matched. Prints medians:
 *
 *   bare_participant startup_cpu_ms <median> ms (runs: ...)
 *   bare_participant create_participant_cpu_ms <median> ms (runs: ...)
 *   bare_participant idle_cpu_ms_per_s <median> ms/s (runs: ...)
 *
 * Written in C so that no C++ runtime is loaded that an agent would not load. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "dds/dds.h"

static double cpu_ms(void) {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return (double)(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) * 1e3 +
         (double)(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e3;
}

static double wall_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec / 1e9;
}

static int discovery_port(int domain, int index) { return 7400 + 250 * domain + 10 + 2 * index; }

/* The launcher's Role::kAgent domain XML (cyclone_config.cpp, domain_xml with small = true). */
static void agent_xml(char* buf, size_t n, int domain) {
  snprintf(buf, n,
           "<CycloneDDS xmlns=\"https://cdds.io/config\">\n"
           "  <Domain id=\"any\">\n"
           "    <General>\n"
           "      <Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>\n"
           "      <AllowMulticast>false</AllowMulticast>\n"
           "    </General>\n"
           "    <Discovery>\n"
           "      <ParticipantIndex>none</ParticipantIndex>\n"
           "      <Peers>\n"
           "        <Peer address=\"127.0.0.1:%d\"/>\n"
           "      </Peers>\n"
           "    </Discovery>\n"
           "    <Internal>\n"
           "      <MultipleReceiveThreads>false</MultipleReceiveThreads>\n"
           "    </Internal>\n"
           "    <Threads>\n"
           "      <Thread name=\"recv\"><StackSize>256 KiB</StackSize></Thread>\n"
           "      <Thread name=\"tev\"><StackSize>256 KiB</StackSize></Thread>\n"
           "      <Thread name=\"gc\"><StackSize>128 KiB</StackSize></Thread>\n"
           "      <Thread name=\"dq.builtins\"><StackSize>256 KiB</StackSize></Thread>\n"
           "      <Thread name=\"dq.user\"><StackSize>256 KiB</StackSize></Thread>\n"
           "    </Threads>\n"
           "    <Tracing><Verbosity>warning</Verbosity><OutputFile>stderr</OutputFile></Tracing>\n"
           "  </Domain>\n"
           "</CycloneDDS>\n",
           discovery_port(domain, 0));
}

/* The world's part (Role::kWorld on one shard, without the monitor as peer). */
static void peer_xml(char* buf, size_t n) {
  snprintf(buf, n,
           "<General><Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces>"
           "<AllowMulticast>false</AllowMulticast></General>"
           "<Discovery><ParticipantIndex>0</ParticipantIndex><Peers/></Discovery>"
           "<Tracing><Verbosity>warning</Verbosity><OutputFile>stderr</OutputFile></Tracing>");
}

static dds_entity_t participant(dds_domainid_t domain, double lease_s) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, (dds_duration_t)(lease_s * 1e9));
  const dds_entity_t pp = dds_create_participant(domain, q, NULL);
  dds_delete_qos(q);
  if (pp < 0) {
    fprintf(stderr, "bare_participant: dds_create_participant: %s\n", dds_strretcode(pp));
    exit(1);
  }
  return pp;
}

/* The agent: one participant, then idle. One line on stdout: startup, create, idle. */
static int agent(int domain, double idle_s, double lease_s) {
  const double before = cpu_ms();
  const dds_entity_t pp = participant((dds_domainid_t)domain, lease_s);
  const double after = cpu_ms();
  /* Idle: discovery with the peer happens in the first tens of milliseconds;
     skip a quarter of a second of it, then count. */
  struct timespec settle = {0, 250 * 1000 * 1000};
  nanosleep(&settle, NULL);
  const double c0 = cpu_ms(), t0 = wall_s();
  const double end = t0 + idle_s;
  for (double now = t0; now < end; now = wall_s()) {
    const double left = end - now;
    struct timespec ts = {(time_t)left, (long)((left - (double)(time_t)left) * 1e9)};
    nanosleep(&ts, NULL);
  }
  const double idle = (cpu_ms() - c0) / (wall_s() - t0);
  printf("%.3f %.3f %.4f\n", after, after - before, idle);
  fflush(stdout);
  dds_delete(pp);
  return 0;
}

/* The top of the launcher's safe range (fixed ports below the ephemeral range), downwards. */
static int claim_domain(int* fd_out) {
  for (int d = 101; d >= 1; --d) {
    char path[64];
    snprintf(path, sizeof path, "/tmp/swarm-dds-domain-%d.lock", d);
    const int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) {
      *fd_out = fd;
      return d;
    }
    close(fd);
  }
  return -1;
}

static int cmp_double(const void* a, const void* b) {
  const double x = *(const double*)a, y = *(const double*)b;
  return x < y ? -1 : x > y;
}

static void print_median(const char* name, const char* unit, double* v, int n) {
  printf("bare_participant %s", name);
  double s[64];
  memcpy(s, v, sizeof(double) * (size_t)n);
  qsort(s, (size_t)n, sizeof(double), cmp_double);
  const double med = n % 2 ? s[n / 2] : (s[n / 2 - 1] + s[n / 2]) / 2;
  printf(" %.3f %s (runs:", med, unit);
  for (int i = 0; i < n; ++i) printf(" %.3f", v[i]);
  printf(")\n");
}

int main(int argc, char** argv) {
  int runs = 5;
  double idle_s = 2.0, lease_s = 1.0;
  int agent_domain = -1;
  for (int i = 1; i < argc; ++i) {
    if (!strcmp(argv[i], "--runs") && i + 1 < argc) runs = atoi(argv[++i]);
    else if (!strcmp(argv[i], "--idle-s") && i + 1 < argc) idle_s = atof(argv[++i]);
    else if (!strcmp(argv[i], "--lease-s") && i + 1 < argc) lease_s = atof(argv[++i]);
    else if (!strcmp(argv[i], "--agent") && i + 1 < argc) agent_domain = atoi(argv[++i]);
    else {
      fprintf(stderr, "usage: %s [--runs N] [--idle-s S] [--lease-s L]\n", argv[0]);
      return 2;
    }
  }
  if (agent_domain >= 0) return agent(agent_domain, idle_s, lease_s);
  if (runs < 1 || runs > 64) {
    fprintf(stderr, "bare_participant: --runs must be 1 to 64\n");
    return 2;
  }

  int lock_fd = -1;
  const int domain = claim_domain(&lock_fd);
  if (domain < 0) {
    fprintf(stderr, "bare_participant: no free DDS domain\n");
    return 1;
  }
  char xml[2048];
  peer_xml(xml, sizeof xml);
  const dds_entity_t dom = dds_create_domain((dds_domainid_t)domain, xml);
  if (dom < 0) {
    fprintf(stderr, "bare_participant: dds_create_domain: %s\n", dds_strretcode(dom));
    return 1;
  }
  const dds_entity_t peer = participant((dds_domainid_t)domain, lease_s);

  char path[] = "/tmp/bare-participant-XXXXXX.xml";
  const int xfd = mkstemps(path, 4);
  if (xfd < 0) {
    perror("bare_participant: mkstemps");
    return 1;
  }
  agent_xml(xml, sizeof xml, domain);
  if (write(xfd, xml, strlen(xml)) != (ssize_t)strlen(xml)) {
    perror("bare_participant: write");
    return 1;
  }
  close(xfd);
  char uri[128];
  snprintf(uri, sizeof uri, "file://%s", path);

  double startup[64], create[64], idle[64], total[64];
  int done = 0;
  for (int r = 0; r < runs; ++r) {
    int fds[2];
    if (pipe(fds) != 0) break;
    const pid_t pid = fork();
    if (pid == 0) {
      dup2(fds[1], STDOUT_FILENO);
      close(fds[0]);
      close(fds[1]);
      char dom_s[16], idle_str[32], lease_str[32];
      snprintf(dom_s, sizeof dom_s, "%d", domain);
      snprintf(idle_str, sizeof idle_str, "%g", idle_s);
      snprintf(lease_str, sizeof lease_str, "%g", lease_s);
      setenv("CYCLONEDDS_URI", uri, 1);
      execl("/proc/self/exe", argv[0], "--agent", dom_s, "--idle-s", idle_str, "--lease-s", lease_str, (char*)NULL);
      _exit(127);
    }
    close(fds[1]);
    char line[256] = {0};
    FILE* in = fdopen(fds[0], "r");
    const int got = in && fgets(line, sizeof line, in) != NULL;
    if (in) fclose(in);
    int status = 0;
    struct rusage ru;
    wait4(pid, &status, 0, &ru);
    if (!got || !WIFEXITED(status) || WEXITSTATUS(status) != 0 ||
        sscanf(line, "%lf %lf %lf", &startup[done], &create[done], &idle[done]) != 3) {
      fprintf(stderr, "bare_participant: run %d failed (status %d)\n", r + 1, status);
      continue;
    }
    total[done] = (double)(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) * 1e3 +
                  (double)(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e3;
    ++done;
  }
  unlink(path);
  dds_delete(peer);
  dds_delete(dom);
  close(lock_fd);
  if (done == 0) return 1;
  print_median("startup_cpu_ms", "ms", startup, done);
  print_median("create_participant_cpu_ms", "ms", create, done);
  print_median("idle_cpu_ms_per_s", "ms/s", idle, done);
  print_median("whole_process_cpu_ms", "ms", total, done);
  return 0;
}
