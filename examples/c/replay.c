/*
 * Replays a closed-loop trace through the C API and checks that its commands are the
 * recorded ones, bit for bit. Two scenarios:
 *
 *   auvpf run uncertain --every 1 --set duration=10 --out DIR
 *   replay uncertain DIR/trajectory.csv
 *
 *   auvpf run remus-tanh --every 1 --out DIR
 *   replay remus-tanh DIR/trajectory.csv
 *
 * The simulator's controller saw the state at t_k (columns x z theta u w q) and its
 * commands are recorded in the same row (F_u_cmd F_q_cmd before saturation, F_u F_q
 * applied, and on the REMUS 100 the propeller and stern-plane commands n_cmd
 * delta_cmd). The trace must hold every sample (--every 1): the controller's observers
 * and path parameter advance by one sample period per call. Both scenarios perturb only
 * the plant (the controller does not know it): `uncertain` is the paper's Table 4
 * Controller 1 on the tanh path of Eq. 36, through auvpf_controller_step;
 * `remus-tanh` is Controller 1 on the REMUS 100, with Prestero's nominal model and the
 * propeller/fin allocation, through auvpf_controller_step2. This program sets both up
 * through the C structs; given the run's scenario.toml as a third argument, it makes the
 * controller from that file's keys instead (auvpf_scenario_from_toml,
 * auvpf_controller_from_scenario), the interface every parameter is reachable through:
 *
 *   replay uncertain DIR/trajectory.csv DIR/scenario.toml
 *
 * The floats in the trace are in shortest round-trip form, so strtod gives back the
 * exact doubles.
 *
 * Build (see examples/c/run.sh):
 *   cc -std=c99 -O2 -Iinclude examples/c/replay.c target/release/libauvpf_c.a \
 *      -lgcc_s -lutil -lrt -lpthread -lm -ldl -o replay
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "auvpf.h"

#define MAX_LINE 8192
#define MAX_COLUMNS 64

enum { T, X, Z, THETA, U, W, Q, F_U_CMD, F_Q_CMD, F_U, F_Q, N_CMD, DELTA_CMD, COLUMNS };
static const char *const COLUMN_NAMES[COLUMNS] = {
    "t", "x", "z", "theta", "u", "w", "q", "F_u_cmd", "F_q_cmd", "F_u", "F_q",
    "n_cmd", "delta_cmd",
};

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

static int fail_api(const char *what, AuvpfStatus status) {
    fprintf(stderr, "replay: %s failed: %s: %s\n", what, auvpf_status_name(status),
            auvpf_last_error());
    return 2;
}

/* Compares one recorded value with what the controller computed. */
static int same(long row, const char *column, double recorded, double computed) {
    if (bits(recorded) == bits(computed)) return 1;
    fprintf(stderr,
            "replay: row %ld, %s: recorded %.17g (0x%016llx), the C API computed %.17g "
            "(0x%016llx)\n",
            row, column, recorded, (unsigned long long)bits(recorded), computed,
            (unsigned long long)bits(computed));
    return 0;
}

/* The controller of the scenario file `toml_path` (a run's scenario.toml), and its
 * sample time, through the keys interface. */
static AuvpfStatus setup_from_file(const char *toml_path, AuvpfController **ctrl,
                                   double *sample_time) {
    static char text[1 << 20];
    AuvpfScenario *scenario = NULL;
    AuvpfStatus s;
    size_t n;
    FILE *f = fopen(toml_path, "r");
    if (f == NULL) {
        perror(toml_path);
        exit(2);
    }
    n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = '\0';
    s = auvpf_scenario_from_toml(text, &scenario);
    if (s != AUVPF_STATUS_OK) return s;
    s = auvpf_config_get(scenario, "sample_time", sample_time);
    if (s == AUVPF_STATUS_OK) s = auvpf_controller_from_scenario(scenario, ctrl);
    auvpf_scenario_free(scenario);
    return s;
}

/* Controller 1 with the `uncertain` scenario's controller parameters: the defaults are
 * those already, and setting them here shows where each one goes. */
static AuvpfStatus setup_uncertain(AuvpfConfig *cfg, AuvpfPath *path) {
    AuvpfStatus s =
        auvpf_config_default(cfg, sizeof *cfg, AUVPF_CONTROLLER_KIND_ESO_NTD_BACKSTEPPING);
    if (s != AUVPF_STATUS_OK) return s;
    cfg->sample_time = 0.001;  /* T, s */
    cfg->omega0 = 0.0;         /* the virtual target starts at the path's beginning */
    cfg->gains.u_d = 2.0;      /* Table 4 */
    cfg->gains.delta = 11.12;  /* look-ahead: 2 vehicle lengths, m */
    cfg->gains.k1 = 5.0;
    cfg->gains.k2 = 5.0;
    cfg->gains.k3 = 1.0;
    cfg->gains.k4 = 1.0;
    cfg->eso.omega1 = 20.0;
    cfg->eso.omega2 = 20.0;
    cfg->eso.omega3 = 20.0;
    cfg->eso.omega4 = 0.5;
    cfg->ntd.r = 100.0;
    cfg->ntd.h = 0.01;
    cfg->limits.f_u = 2000.0;  /* N */
    cfg->limits.f_q = 2000.0;  /* N·m */
    /* cfg->vehicle: the Table 2 nominal model (the plant's perturbation is unknown to
     * the controller); cfg->guidance: plain LOS (Eq. 8). */

    s = auvpf_path_default(path, sizeof *path, AUVPF_PATH_KIND_TANH);
    if (s != AUVPF_STATUS_OK) return s;
    path->tanh.z0 = 10.0; /* Eq. 36: z_F = 10[1 + 0.25 tanh((x - 75)/15)] */
    path->tanh.amplitude = 0.25;
    path->tanh.center = 75.0;
    path->tanh.width = 15.0;
    return AUVPF_STATUS_OK;
}

/* Controller 1 on the REMUS 100 as scenarios/remus-tanh.toml has it: the vehicle's
 * defaults, then the scenario's gains. */
static AuvpfStatus setup_remus_tanh(AuvpfConfig *cfg, AuvpfPath *path) {
    AuvpfStatus s = auvpf_config_default_for_vehicle(
        cfg, sizeof *cfg, AUVPF_CONTROLLER_KIND_ESO_NTD_BACKSTEPPING,
        AUVPF_VEHICLE_KIND_REMUS100);
    if (s != AUVPF_STATUS_OK) return s;
    /* cfg->vehicle: the paper-form model derived from Prestero's coefficients at
     * 1.5 m/s (SPEC §10); the allocation uses Prestero's K_T and M_uudelta and the
     * actuator limits, SPEC §10's defaults, set here to show where they go. */
    cfg->actuators.n_max = 2500.0 * 2.0 * 3.14159265358979323846 / 60.0; /* rad/s */
    cfg->actuators.delta_max = 15.0 * 3.14159265358979323846 / 180.0;    /* rad */
    cfg->sample_time = 0.001;
    cfg->gains.u_d = 1.5;   /* m/s */
    cfg->gains.delta = 3.2; /* m: 2 hull lengths */
    cfg->gains.k1 = 1.0;    /* Table 4: 5 (the fin would sit at its stop) */
    cfg->gains.k4 = 0.5;    /* Table 4: 1 */

    s = auvpf_path_default(path, sizeof *path, AUVPF_PATH_KIND_TANH);
    if (s != AUVPF_STATUS_OK) return s;
    path->tanh.z0 = 10.0; /* z_F = 10[1 + 0.25 tanh((x - 40)/10)]: a 5 m dive */
    path->tanh.amplitude = 0.25;
    path->tanh.center = 40.0;
    path->tanh.width = 10.0;
    return AUVPF_STATUS_OK;
}

int main(int argc, char **argv) {
    static char line[MAX_LINE];
    char *fields[MAX_COLUMNS];
    int column[COLUMNS];
    int n_columns, i, remus, needed;
    long row = 0;
    FILE *f;
    AuvpfConfig cfg;
    AuvpfPath path;
    AuvpfController *ctrl = NULL;
    AuvpfStatus s;

    if ((argc != 3 && argc != 4) ||
        (strcmp(argv[1], "uncertain") != 0 && strcmp(argv[1], "remus-tanh") != 0)) {
        fprintf(stderr,
                "usage: %s uncertain|remus-tanh TRAJECTORY.csv [SCENARIO.toml] (from "
                "`auvpf run SCENARIO --every 1`)\n",
                argv[0]);
        return 2;
    }
    remus = strcmp(argv[1], "remus-tanh") == 0;
    needed = remus ? COLUMNS : N_CMD; /* the actuator columns only on the REMUS */
    if (argc == 4) {
        s = setup_from_file(argv[3], &ctrl, &cfg.sample_time);
        if (s != AUVPF_STATUS_OK) return fail_api("the controller of the scenario file", s);
    } else {
        s = remus ? setup_remus_tanh(&cfg, &path) : setup_uncertain(&cfg, &path);
        if (s != AUVPF_STATUS_OK) return fail_api("the set-up", s);
        s = auvpf_controller_new(&cfg, &path, &ctrl);
        if (s != AUVPF_STATUS_OK) return fail_api("auvpf_controller_new", s);
    }

    f = fopen(argv[2], "r");
    if (f == NULL) {
        perror(argv[2]);
        return 2;
    }
    if (fgets(line, sizeof line, f) == NULL) {
        fprintf(stderr, "replay: %s is empty\n", argv[2]);
        return 2;
    }
    n_columns = split(line, fields);
    for (i = 0; i < needed; i++) {
        int c;
        column[i] = -1;
        for (c = 0; c < n_columns; c++)
            if (strcmp(fields[c], COLUMN_NAMES[i]) == 0) column[i] = c;
        if (column[i] < 0) {
            fprintf(stderr, "replay: %s has no column `%s`\n", argv[2], COLUMN_NAMES[i]);
            return 2;
        }
    }

    while (fgets(line, sizeof line, f) != NULL) {
        double v[COLUMNS];
        AuvpfMeasurement m;
        AuvpfCommand cmd;
        AuvpfCommand2 cmd2;
        AuvpfTelemetry tel;
        int ok;
        if (strchr(line, '\n') == NULL && !feof(f)) {
            fprintf(stderr, "replay: row %ld is longer than %d bytes\n", row, MAX_LINE);
            return 2;
        }
        if (split(line, fields) != n_columns) {
            fprintf(stderr, "replay: row %ld has the wrong number of fields\n", row);
            return 2;
        }
        for (i = 0; i < needed; i++) {
            char *end;
            v[i] = strtod(fields[column[i]], &end);
            if (end == fields[column[i]] || *end != '\0') {
                fprintf(stderr, "replay: row %ld, %s: `%s` is not a number\n", row,
                        COLUMN_NAMES[i], fields[column[i]]);
                return 2;
            }
        }
        /* Every sample must be there: t_k = k T. */
        if (v[T] < row * cfg.sample_time - 1e-9 || v[T] > row * cfg.sample_time + 1e-9) {
            fprintf(stderr,
                    "replay: row %ld has t = %.17g, not %g: the trace must hold every "
                    "sample (auvpf run --every 1)\n",
                    row, v[T], row * cfg.sample_time);
            return 2;
        }

        m.x = v[X];
        m.z = v[Z];
        m.theta = v[THETA];
        m.u = v[U];
        m.w = v[W];
        m.q = v[Q];
        if (remus) {
            s = auvpf_controller_step2(ctrl, &m, &cmd2, sizeof cmd2);
            if (s != AUVPF_STATUS_OK) return fail_api("auvpf_controller_step2", s);
            if (cmd2.has_actuators != 1) {
                fprintf(stderr, "replay: row %ld: no actuator commands on the REMUS\n", row);
                return 1;
            }
            cmd.f_u = cmd2.f_u;
            cmd.f_q = cmd2.f_q;
        } else {
            s = auvpf_controller_step(ctrl, &m, &cmd);
            if (s != AUVPF_STATUS_OK) return fail_api("auvpf_controller_step", s);
        }
        s = auvpf_controller_telemetry(ctrl, &tel, sizeof tel);
        if (s != AUVPF_STATUS_OK) return fail_api("auvpf_controller_telemetry", s);

        ok = same(row, "F_u_cmd", v[F_U_CMD], tel.f_u_cmd) &&
             same(row, "F_q_cmd", v[F_Q_CMD], tel.f_q_cmd) &&
             same(row, "F_u", v[F_U], cmd.f_u) && same(row, "F_q", v[F_Q], cmd.f_q);
        if (ok && remus)
            ok = same(row, "n_cmd", v[N_CMD], cmd2.n_cmd) &&
                 same(row, "delta_cmd", v[DELTA_CMD], cmd2.delta_cmd);
        if (!ok) {
            auvpf_controller_free(ctrl);
            return 1;
        }
        row++;
    }
    fclose(f);
    if (row == 0) {
        fprintf(stderr, "replay: %s has no samples\n", argv[2]);
        return 2;
    }
    printf("replay: %ld samples (t = 0 .. %g s) of %s through %s: F_u_cmd, F_q_cmd, F_u, "
           "F_q%s equal the recorded values bit for bit\n",
           row, (row - 1) * cfg.sample_time, argv[1], auvpf_controller_name(ctrl),
           remus ? ", n_cmd and delta_cmd" : "");
    auvpf_controller_free(ctrl);
    return 0;
}
