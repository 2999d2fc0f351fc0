/*
 * Flies a 3-D scenario's controller (SPEC §17: the 6-DOF REMUS 100) through the C API
 * over a closed-loop trace of `auvpf run`, and checks that every command and every
 * signal it computes is the recorded one, bit for bit:
 *
 *   auvpf run remus-helix --every 1 --set duration=60 --out DIR
 *   fly3d DIR/trajectory.csv DIR/scenario.toml
 *
 * The controller is made from the run's scenario.toml (auvpf_controller3d_from_toml), so
 * any 3-D scenario works: Controller 1 in 3-D (`eso-ntd-backstepping`) or
 * `pid-depth-heading`. At each sample it is given the 12-state measurement the
 * simulator's controller saw (columns x y z phi theta psi u v w p q r: m, rad, m/s,
 * rad/s) and returns what the run applied: the forces F_u, F_q, F_r and the propeller,
 * stern-plane and rudder commands n_cmd, delta_cmd, delta_r_cmd; its signals
 * (x_F … omega, then the law's: d_r_hat, r_c, …) are the columns of the same names. The
 * trace must hold every sample (--every 1): the observers and the path parameter
 * advance by one sample period per call. The floats of the trace are in shortest
 * round-trip form, so strtod gives back the exact doubles.
 *
 * Build (see examples/c/run.sh):
 *   cc -std=c99 -O2 -Iinclude crates/auvpf-c/examples/fly3d.c \
 *      target/release/libauvpf_c.a -lgcc_s -lutil -lrt -lpthread -lm -ldl -o fly3d
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "auvpf.h"

#define MAX_LINE 16384
#define MAX_COLUMNS 128
#define MAX_SIGNALS 64

static const char *const STATES[12] = {"x", "y",   "z", "phi", "theta", "psi",
                                       "u", "v",   "w", "p",   "q",     "r"};
static const char *const COMMANDS[6] = {"F_u", "F_q", "F_r", "n_cmd", "delta_cmd",
                                        "delta_r_cmd"};

static uint64_t bits(double v) {
    uint64_t b;
    memcpy(&b, &v, sizeof b);
    return b;
}

/* Splits `line` at commas in place; returns the number of fields. */
static int split(char *line, char *fields[MAX_COLUMNS]) {
    int n = 0;
    char *p = line;
    line[strcspn(line, "\r\n")] = '\0';
    while (n < MAX_COLUMNS) {
        fields[n++] = p;
        p = strchr(p, ',');
        if (p == NULL) break;
        *p++ = '\0';
    }
    return n;
}

/* The index of column `name` in the header, or -1. */
static int find(char *header[], int n, const char *name) {
    int i;
    for (i = 0; i < n; i++)
        if (strcmp(header[i], name) == 0) return i;
    return -1;
}

static int fail_api(const char *what, AuvpfStatus status) {
    fprintf(stderr, "fly3d: %s failed: %s (key `%s`): %s\n", what, auvpf_status_name(status),
            auvpf_last_error_key(), auvpf_last_error());
    return 2;
}

/* Compares one recorded value with what the controller computed. */
static int same(long row, const char *column, double recorded, double computed) {
    if (bits(recorded) == bits(computed)) return 1;
    fprintf(stderr,
            "fly3d: row %ld, %s: recorded %.17g (0x%016llx), the C API computed %.17g "
            "(0x%016llx)\n",
            row, column, recorded, (unsigned long long)bits(recorded), computed,
            (unsigned long long)bits(computed));
    return 0;
}

int main(int argc, char **argv) {
    static char text[1 << 20];
    static char line[MAX_LINE];
    static char header_line[MAX_LINE];
    char *header[MAX_COLUMNS];
    char *fields[MAX_COLUMNS];
    int state_col[12], command_col[6], signal_col[MAX_SIGNALS];
    double signals[MAX_SIGNALS];
    int n_header, i;
    size_t n, n_signals;
    long row = 0;
    FILE *f;
    AuvpfController3d *ctrl = NULL;
    AuvpfStatus s;

    if (argc != 3) {
        fprintf(stderr,
                "usage: %s TRAJECTORY.csv SCENARIO.toml (from `auvpf run SCENARIO --every 1` "
                "of a 3-D scenario)\n",
                argv[0]);
        return 2;
    }
    f = fopen(argv[2], "r");
    if (f == NULL) {
        perror(argv[2]);
        return 2;
    }
    n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = '\0';
    s = auvpf_controller3d_from_toml(text, &ctrl);
    if (s != AUVPF_STATUS_OK) return fail_api("auvpf_controller3d_from_toml", s);

    f = fopen(argv[1], "r");
    if (f == NULL) {
        perror(argv[1]);
        return 2;
    }
    if (fgets(header_line, sizeof header_line, f) == NULL) {
        fprintf(stderr, "fly3d: %s is empty\n", argv[1]);
        return 2;
    }
    n_header = split(header_line, header);
    for (i = 0; i < 12; i++) state_col[i] = find(header, n_header, STATES[i]);
    for (i = 0; i < 6; i++) command_col[i] = find(header, n_header, COMMANDS[i]);
    s = auvpf_controller3d_signal_count(ctrl, &n_signals);
    if (s != AUVPF_STATUS_OK) return fail_api("auvpf_controller3d_signal_count", s);
    if (n_signals > MAX_SIGNALS) {
        fprintf(stderr, "fly3d: %zu signals, more than %d\n", n_signals, MAX_SIGNALS);
        return 2;
    }
    for (i = 0; i < (int)n_signals; i++)
        signal_col[i] = find(header, n_header, auvpf_controller3d_signal_name(ctrl, (size_t)i));
    for (i = 0; i < 12; i++)
        if (state_col[i] < 0) {
            fprintf(stderr, "fly3d: no column %s: not a 3-D trace\n", STATES[i]);
            return 2;
        }
    for (i = 0; i < 6; i++)
        if (command_col[i] < 0) {
            fprintf(stderr, "fly3d: no column %s\n", COMMANDS[i]);
            return 2;
        }
    for (i = 0; i < (int)n_signals; i++)
        if (signal_col[i] < 0) {
            fprintf(stderr, "fly3d: no column %s\n",
                    auvpf_controller3d_signal_name(ctrl, (size_t)i));
            return 2;
        }

    while (fgets(line, sizeof line, f) != NULL) {
        double v[MAX_COLUMNS];
        AuvpfMeasurement3d m;
        AuvpfCommand3d cmd;
        double got[6];
        int n_fields = split(line, fields), ok = 1;
        if (n_fields != n_header) {
            fprintf(stderr, "fly3d: row %ld has %d fields, the header %d\n", row, n_fields,
                    n_header);
            return 2;
        }
        for (i = 0; i < n_fields; i++) v[i] = strtod(fields[i], NULL);
        m.x = v[state_col[0]];
        m.y = v[state_col[1]];
        m.z = v[state_col[2]];
        m.phi = v[state_col[3]];
        m.theta = v[state_col[4]];
        m.psi = v[state_col[5]];
        m.u = v[state_col[6]];
        m.v = v[state_col[7]];
        m.w = v[state_col[8]];
        m.p = v[state_col[9]];
        m.q = v[state_col[10]];
        m.r = v[state_col[11]];
        s = auvpf_controller3d_step(ctrl, &m, &cmd, sizeof cmd);
        if (s != AUVPF_STATUS_OK) return fail_api("auvpf_controller3d_step", s);
        s = auvpf_controller3d_signals(ctrl, signals, MAX_SIGNALS);
        if (s != AUVPF_STATUS_OK) return fail_api("auvpf_controller3d_signals", s);
        got[0] = cmd.f_u;
        got[1] = cmd.f_q;
        got[2] = cmd.f_r;
        got[3] = cmd.n_cmd;
        got[4] = cmd.delta_s_cmd;
        got[5] = cmd.delta_r_cmd;
        for (i = 0; i < 6; i++) ok &= same(row, COMMANDS[i], v[command_col[i]], got[i]);
        for (i = 0; i < (int)n_signals; i++)
            ok &= same(row, header[signal_col[i]], v[signal_col[i]], signals[i]);
        if (!ok) return 1;
        row++;
    }
    fclose(f);
    if (row == 0) {
        fprintf(stderr, "fly3d: %s has no samples\n", argv[1]);
        return 2;
    }
    printf("fly3d: %s through the C API over %ld samples: F_u F_q F_r n_cmd delta_cmd "
           "delta_r_cmd and %zu signals equal the trace's bit for bit\n",
           auvpf_controller3d_name(ctrl), row, n_signals);
    auvpf_controller3d_free(ctrl);
    return 0;
}
