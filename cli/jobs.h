/* The rotyre command-line jobs. Each takes the arguments after the job name (argv[0] is
 * the job name) and returns the process exit status (0 ok, 1 failure, 2 usage error,
 * 128 + the signal when stopped by SIGINT / SIGTERM: interrupt.h). */
#ifndef ROTYRE_CLI_JOBS_H
#define ROTYRE_CLI_JOBS_H

typedef struct cli_job {
    const char *name;
    const char *summary;
    int (*run)(int argc, char **argv);
} cli_job;

int job_check_tyre(int argc, char **argv);
int job_road(int argc, char **argv);
int job_static(int argc, char **argv);
int job_roll(int argc, char **argv);
int job_cleat(int argc, char **argv);
int job_poster(int argc, char **argv);
int job_modes(int argc, char **argv);
int job_steady(int argc, char **argv);
int job_campbell(int argc, char **argv);
int job_linearise(int argc, char **argv);
int job_tf(int argc, char **argv);
int job_linsim(int argc, char **argv);
int job_compare(int argc, char **argv);
int job_envelope(int argc, char **argv);
int job_demo(int argc, char **argv);

#endif
