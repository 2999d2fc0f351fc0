/* A second FMI 2.0 co-simulation importer (issue 26), in C against the standard's
 * fmi2 headers as FMPy's package ships them (scripts/fmu-check.sh passes their directory
 * with -I at build time; nothing of them is copied here). It dlopens the controller's
 * and the plant's shared libraries from two unzipped FMUs and closes the loop, as
 * scripts/fmu_check.py's FMPy master does:
 *
 *   importer CONTROLLER_DIR PLANT_DIR OUT.csv EVERY
 *
 * Each sample k (t = k·T, T the description's DefaultExperiment stepSize, up to its
 * stopTime): the plant's outputs named x, z, theta, u, w, q go to the controller's
 * inputs of the same names; the controller steps from t by T; its outputs named as the
 * plant's inputs (F_u, F_q, and n_cmd, delta_cmd on the REMUS 100) go to the plant,
 * which steps from t by T. Every EVERY-th sample is written to OUT.csv (t, the state,
 * the commands, %.17g: the doubles exactly).
 *
 * Before the loop it checks FMI's error behaviour on a third instance: a bad parameter
 * (controller.eso.omega1 = -1, or a NaN) and a NaN input return fmi2Error, and the logger
 * receives a message that names them.
 *
 * modelDescription.xml is read by a line scanner that knows the auvpf generator's layout
 * (one <ScalarVariable name=… valueReference=… causality=…> per line): enough for this
 * test, not a general XML parser. */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2FunctionTypes.h"

#define MAX_VARS 256
#define NAME 128

typedef struct {
    char name[NAME];
    fmi2ValueReference vr;
    char causality[32];
} Var;

typedef struct {
    char dir[4096];
    char guid[64];
    char id[64];
    double step, stop;
    Var vars[MAX_VARS];
    int n;
    void *lib;
    fmi2InstantiateTYPE *instantiate;
    fmi2FreeInstanceTYPE *free_instance;
    fmi2SetupExperimentTYPE *setup;
    fmi2EnterInitializationModeTYPE *enter;
    fmi2ExitInitializationModeTYPE *exit_init;
    fmi2TerminateTYPE *terminate;
    fmi2GetRealTYPE *get;
    fmi2SetRealTYPE *set;
    fmi2DoStepTYPE *step_fn;
    fmi2Component c;
} Fmu;

static char last_message[1024];

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    va_list ap;
    (void)env;
    va_start(ap, message);
    vsnprintf(last_message, sizeof last_message, message, ap);
    va_end(ap);
    fprintf(stderr, "[%s %s %d] %s\n", name, category, (int)status, last_message);
}

static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

static int die(const char *what, const char *detail) {
    fprintf(stderr, "importer: %s%s%s\n", what, detail ? ": " : "", detail ? detail : "");
    exit(1);
}

/* The value of attribute `attr` in `line` into `out` (size n); 0 if absent. */
static int attribute(const char *line, const char *attr, char *out, size_t n) {
    char key[64];
    const char *p, *e;
    snprintf(key, sizeof key, " %s=\"", attr);
    p = strstr(line, key);
    if (!p) return 0;
    p += strlen(key);
    e = strchr(p, '"');
    if (!e || (size_t)(e - p) >= n) return 0;
    memcpy(out, p, (size_t)(e - p));
    out[e - p] = '\0';
    return 1;
}

static void *symbol(Fmu *f, const char *name) {
    void *s = dlsym(f->lib, name);
    if (!s) die("missing symbol", name);
    return s;
}

static void load(Fmu *f, const char *dir) {
    char path[4400], line[4096], text[64];
    FILE *x;
    snprintf(f->dir, sizeof f->dir, "%s", dir);
    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    x = fopen(path, "r");
    if (!x) die("cannot open", path);
    f->n = 0;
    while (fgets(line, sizeof line, x)) {
        if (strstr(line, "<fmiModelDescription")) attribute(line, "guid", f->guid, sizeof f->guid);
        if (strstr(line, "<CoSimulation")) attribute(line, "modelIdentifier", f->id, sizeof f->id);
        if (strstr(line, "<DefaultExperiment")) {
            if (attribute(line, "stepSize", text, sizeof text)) f->step = strtod(text, NULL);
            if (attribute(line, "stopTime", text, sizeof text)) f->stop = strtod(text, NULL);
        }
        if (strstr(line, "<ScalarVariable")) {
            Var *v = &f->vars[f->n];
            if (f->n == MAX_VARS) die("too many variables in", path);
            if (!attribute(line, "name", v->name, sizeof v->name)
                || !attribute(line, "valueReference", text, sizeof text)
                || !attribute(line, "causality", v->causality, sizeof v->causality))
                die("cannot read a ScalarVariable of", path);
            v->vr = (fmi2ValueReference)strtoul(text, NULL, 10);
            f->n++;
        }
    }
    fclose(x);
    if (!f->guid[0] || !f->id[0] || f->step <= 0) die("incomplete description", path);
    snprintf(path, sizeof path, "%s/binaries/linux64/%s.so", dir, f->id);
    f->lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!f->lib) die("dlopen", dlerror());
    /* POSIX: a function pointer from dlsym goes through a data pointer. */
    *(void **)&f->instantiate = symbol(f, "fmi2Instantiate");
    *(void **)&f->free_instance = symbol(f, "fmi2FreeInstance");
    *(void **)&f->setup = symbol(f, "fmi2SetupExperiment");
    *(void **)&f->enter = symbol(f, "fmi2EnterInitializationMode");
    *(void **)&f->exit_init = symbol(f, "fmi2ExitInitializationMode");
    *(void **)&f->terminate = symbol(f, "fmi2Terminate");
    *(void **)&f->get = symbol(f, "fmi2GetReal");
    *(void **)&f->set = symbol(f, "fmi2SetReal");
    *(void **)&f->step_fn = symbol(f, "fmi2DoStep");
}

static fmi2Component instantiate(Fmu *f, const char *name) {
    char uri[4400];
    fmi2Component c;
    snprintf(uri, sizeof uri, "file://%s/resources", f->dir);
    c = f->instantiate(name, fmi2CoSimulation, f->guid, uri, &callbacks, fmi2False, fmi2False);
    if (!c) die("fmi2Instantiate failed for", f->dir);
    return c;
}

static void start(Fmu *f, fmi2Component c) {
    if (f->setup(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK
        || f->enter(c) != fmi2OK || f->exit_init(c) != fmi2OK)
        die("initialization failed for", f->dir);
}

static const Var *find(const Fmu *f, const char *name, const char *causality) {
    int i;
    for (i = 0; i < f->n; i++)
        if (!strcmp(f->vars[i].name, name) && !strcmp(f->vars[i].causality, causality))
            return &f->vars[i];
    return NULL;
}

static void check_errors(Fmu *ctrl) {
    fmi2Component c = instantiate(ctrl, "errors");
    /* An ESO bandwidth must be > 0; any other parameter is given a NaN. */
    const Var *p = find(ctrl, "controller.eso.omega1", "parameter"), *w = find(ctrl, "w", "input");
    double nan = NAN, bad = p ? -1.0 : nan;
    int i;
    for (i = 0; i < ctrl->n && !p; i++)
        if (!strcmp(ctrl->vars[i].causality, "parameter")) p = &ctrl->vars[i];
    if (!p || !w) die("no parameter or no input w in", ctrl->dir);
    last_message[0] = '\0';
    if (ctrl->set(c, &p->vr, 1, &bad) != fmi2Error) die("a bad parameter was accepted", p->name);
    if (!strstr(last_message, p->name)) die("the message does not name the key", last_message);
    printf("C importer: %s = %g refused: %s\n", p->name, bad, last_message);
    start(ctrl, c);
    last_message[0] = '\0';
    if (ctrl->set(c, &w->vr, 1, &nan) != fmi2Error) die("a NaN input was accepted", "w");
    if (!strstr(last_message, "input w")) die("the message does not name the input", last_message);
    printf("C importer: w = NaN refused: %s\n", last_message);
    ctrl->free_instance(c);
}

int main(int argc, char **argv) {
    static Fmu ctrl, plant;
    static const char *state[6] = {"x", "z", "theta", "u", "w", "q"};
    fmi2ValueReference s_out[6], s_in[6], c_out[8], c_in[8];
    const char *cmd_names[8];
    double values[8];
    int i, nc = 0;
    long k, n, every;
    FILE *out;
    if (argc != 5) {
        fprintf(stderr, "usage: importer CONTROLLER_DIR PLANT_DIR OUT.csv EVERY\n");
        return 2;
    }
    every = strtol(argv[4], NULL, 10);
    load(&ctrl, argv[1]);
    load(&plant, argv[2]);
    check_errors(&ctrl);
    for (i = 0; i < 6; i++) {
        const Var *a = find(&plant, state[i], "output"), *b = find(&ctrl, state[i], "input");
        if (!a || !b) die("state variable missing", state[i]);
        s_out[i] = a->vr;
        s_in[i] = b->vr;
    }
    for (i = 0; i < plant.n; i++) {
        const Var *v = &plant.vars[i], *o;
        if (strcmp(v->causality, "input")) continue;
        if (nc == 8) die("too many plant inputs", NULL);
        o = find(&ctrl, v->name, "output");
        if (!o) die("the controller has no output for the plant's input", v->name);
        cmd_names[nc] = v->name;
        c_out[nc] = o->vr;
        c_in[nc++] = v->vr;
    }
    ctrl.c = instantiate(&ctrl, "controller");
    plant.c = instantiate(&plant, "plant");
    start(&ctrl, ctrl.c);
    start(&plant, plant.c);
    out = fopen(argv[3], "w");
    if (!out) die("cannot write", argv[3]);
    fprintf(out, "t,x,z,theta,u,w,q");
    for (i = 0; i < nc; i++) fprintf(out, ",%s", cmd_names[i]);
    fprintf(out, "\n");
    n = lround(ctrl.stop / ctrl.step);
    for (k = 0; k <= n; k++) {
        double t = (double)k * ctrl.step, x[6];
        if (plant.get(plant.c, s_out, 6, x) != fmi2OK) die("fmi2GetReal (plant)", NULL);
        if (ctrl.set(ctrl.c, s_in, 6, x) != fmi2OK) die("fmi2SetReal (controller)", NULL);
        if (ctrl.step_fn(ctrl.c, t, ctrl.step, fmi2True) != fmi2OK) die("fmi2DoStep (controller)", NULL);
        if (ctrl.get(ctrl.c, c_out, (size_t)nc, values) != fmi2OK) die("fmi2GetReal (controller)", NULL);
        if (plant.set(plant.c, c_in, (size_t)nc, values) != fmi2OK) die("fmi2SetReal (plant)", NULL);
        if (k % every == 0) {
            fprintf(out, "%.17g", t);
            for (i = 0; i < 6; i++) fprintf(out, ",%.17g", x[i]);
            for (i = 0; i < nc; i++) fprintf(out, ",%.17g", values[i]);
            fprintf(out, "\n");
        }
        if (k < n && plant.step_fn(plant.c, t, ctrl.step, fmi2True) != fmi2OK)
            die("fmi2DoStep (plant)", last_message);
    }
    fclose(out);
    ctrl.terminate(ctrl.c);
    plant.terminate(plant.c);
    ctrl.free_instance(ctrl.c);
    plant.free_instance(plant.c);
    dlclose(ctrl.lib);
    dlclose(plant.lib);
    printf("C importer: %ld samples of T = %g s, %d commands -> %s\n", n + 1, ctrl.step, nc, argv[3]);
    return 0;
}
