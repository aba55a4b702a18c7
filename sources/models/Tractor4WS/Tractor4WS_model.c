/* Tractor4WS: the 4WD-4WS (and 2WS) tractor of Itoh, Oida & Yamazaki (1999) as an FMU.
 *
 * This file only maps the value array of the XML (top-level modelDescription.xml, table
 * generated into Tractor4WS_vars.h) to the physics' structs (tractor.h) and back, and turns
 * the physics' status bits into log messages. The FMI plumbing is fmi2_layer.c's; the
 * equations are in sources/physics/.
 *
 * Data path: fmi2SetReal(steeringWheelAngle) -> v[] -> inputs_from() -> tractor_advance()
 * (steering -> wheel kinematics and loads -> driveline slip solve with wheel_soil -> forces ->
 * Runge-Kutta-Gill) -> outputs_to() -> v[] -> fmi2GetReal(yawRate).
 * Parameters: fmi2SetReal(soil.cohesion) -> v[] -> parameters_changed() -> params_from() ->
 * tractor_configure() (validated, geometry and steering derived, cache dropped) -> the
 * TractorState, which every later call uses (docs/development.md, "Parameters and derived
 * state").
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "Tractor4WS_vars.h"
#include "fmu_model.h"
#include "soil_map.h"
#include "terrain.h"
#include "tractor.h"
#include "tractor_values.h"
#include "status_notes.h"

/* The model's working data: POD, copied and serialized verbatim by the FMI layer. */
typedef struct ModelState {
    TractorState tractor;
    unsigned logged;        /* PHYS_* bits whose episode has been logged and not yet ended */
    int rut_warned;         /* the wongReece rut-recovery note was logged (once per instance) */
} ModelState;

/* Under wheel.stressModel = wongReece the standard wheel of Wong & Reece has its exit angle at
 * the bottom (theta2 = 0, soil.rutRecovery = 0.5); any other value is this model's extension
 * (docs/model.md section 6, "wongReece and the rut recovery"). Said once, at initialisation. */
static void note_rut_recovery(FmuContext *ctx, ModelState *m, const TractorParams *p)
{
    if (m->rut_warned || p->wheel.stress_model != STRESS_WONG_REECE || p->soil.aw == 0.5) return;
    m->rut_warned = 1;
    fmu_log(ctx, FMU_WARNING, "logStatusWarning",
            "wheel.stressModel = wongReece with soil.rutRecovery = %g: Wong and Reece's standard "
            "wheel has rutRecovery 0.5 (exit angle 0); with 0.5 the default tractor cannot move "
            "on the default soil (docs/model.md)", p->soil.aw);
}

/* ---- the terrain memory (terrain.h, docs/terrain_memory.md) --------------------------------
 * The field's memory is a table of cells too large to copy before every doStep (16 bytes a
 * slot, 4/3 terrain.maxCells slots), so it is the model's variable-size block (FmuModelBlock,
 * fmu_model.h) beside the fixed-size ModelState:
 *  - allocated when the parameters are known (initialize: exitInitializationMode, or an
 *    output read in initialization mode; allocated again only when terrain.maxCells
 *    changed), freed with the instance (and by Reset);
 *  - a failed or discarded doStep is undone by a journal (terrain.h, TerrainJournal): every
 *    slot the step writes keeps its old contents first, once, and the journal puts them back.
 *    A journal, not a copy of the table or copy-on-write pages: a step writes a few dozen
 *    cells of a table of up to millions, so the journal costs a bit test per write, nothing
 *    per step, and its arrays (20 bytes a slot, one bit a slot of marks) are written only as
 *    far as a step writes (all of it only when the cap forgets half the table);
 *  - the FMU state carries its saved form: 4 bytes of flags (bit 0: the cap was reported),
 *    then terrain_save's count and cells (nothing with terrain.memory = off); a state from
 *    outside is loaded by terrain_load into a candidate table (every cell checked) and only
 *    then taken. */
#define TB_FLAG_CAP_WARNED 1u

/* A soil map read from soil.map (soil_map.h), with the name it was read from. */
typedef struct MapSlot {
    SoilMap *map;                      /* NULL: none */
    char file[FMU_STRING_MAX + 1];
} MapSlot;

typedef struct TerrainBlock {
    Terrain live;              /* the memory; live.cells NULL: terrain.memory = off */
    TerrainJournal journal;    /* the undo of the doStep in progress */
    uint32_t journal_slots;    /* slots the journal's arrays hold */
    unsigned warned, warned_at_begin;   /* the cap was reported (now, at the step's start) */
    Terrain cand;              /* a candidate FMU state's memory (cells NULL: none) */
    unsigned cand_warned;
    int cand_ready;            /* cand was checked and may be taken */
    /* the soil map (soil.map; docs/soil_map.md), beside the memory in the model's block: not
     * part of the FMU state (it is read from the fixed soil.map and the soil.* values) */
    MapSlot map_live;          /* the map the instance's values give */
    MapSlot map_cand;          /* another one: of a candidate state, or of new soil.* values */
    const SoilMap *map_check;  /* the map of the candidate state being checked (NULL: none) */
    const SoilMap *map_used;   /* the map the instance's values give (NULL: soil.map empty) */
    int map_stale;             /* a parameter changed since map_used was found */
} TerrainBlock;

static TerrainBlock *terrain_block(FmuContext *ctx, int create)
{
    void **slot = fmu_block(ctx);
    if (!*slot && create) *slot = fmu_alloc(ctx, 1, sizeof(TerrainBlock));
    return (TerrainBlock *)*slot;
}

/* The memory the physics works on: NULL with terrain.memory = off. */
static Terrain *terrain_of(FmuContext *ctx)
{
    TerrainBlock *b = terrain_block(ctx, 0);
    return b && b->live.cells ? &b->live : NULL;
}

static void table_free(FmuContext *ctx, Terrain *t)
{
    fmu_free(ctx, t->cells);
    memset(t, 0, sizeof *t);
}

/* t's table for the parameters p, empty: the same table when its size fits, else a new one.
 * 0 when out of memory (t then has none). */
static int table_ready(FmuContext *ctx, Terrain *t, const TerrainParams *p)
{
    size_t slots = terrain_slots(p->max_cells);
    TerrainCell *cells = t->cells;
    if (!cells || t->slots != slots) {
        table_free(ctx, t);
        cells = (TerrainCell *)fmu_alloc(ctx, slots, sizeof(TerrainCell));
        if (!cells) return 0;
    }
    terrain_init(t, p, cells, slots);
    return 1;
}

/* The journal's arrays for tables of `slots` slots (they only grow); 0 when out of memory,
 * with the arrays as they were (still those of the table in use). */
static int journal_ready(FmuContext *ctx, TerrainBlock *b, size_t slots)
{
    TerrainJournal *j = &b->journal;
    uint32_t *slot;
    TerrainCell *old;
    unsigned char *mark;
    if (b->journal_slots >= slots && j->slot) return 1;
    slot = (uint32_t *)fmu_alloc(ctx, slots, sizeof(uint32_t));
    old = (TerrainCell *)fmu_alloc(ctx, slots, sizeof(TerrainCell));
    mark = (unsigned char *)fmu_alloc(ctx, terrain_journal_mark_bytes(slots), 1);
    if (!slot || !old || !mark) {
        fmu_free(ctx, slot);
        fmu_free(ctx, old);
        fmu_free(ctx, mark);
        return 0;
    }
    fmu_free(ctx, j->slot);
    fmu_free(ctx, j->old);
    fmu_free(ctx, j->mark);
    memset(j, 0, sizeof *j);   /* empty, all marks clear: no step is in progress */
    j->slot = slot;
    j->old = old;
    j->mark = mark;
    b->journal_slots = (uint32_t)slots;
    return 1;
}

static void log_no_memory(FmuContext *ctx, const TerrainParams *p)
{
    fmu_log(ctx, FMU_ERROR, "logStatusError",
            "terrain.maxCells = %d: out of memory for the terrain memory's table and journal "
            "(%.4g MB); use a smaller terrain.maxCells", p->max_cells,
            (double)terrain_slots(p->max_cells) * (2.0 * sizeof(TerrainCell) + 4.0 + 0.125) / 1e6);
}

/* initialize: an empty memory for the parameters p (none with terrain.memory = off). */
static FmuStatus terrain_start(FmuContext *ctx, const TerrainParams *p)
{
    TerrainBlock *b = terrain_block(ctx, p->memory == TERRAIN_MEMORY_ON);
    if (!b) {
        if (p->memory != TERRAIN_MEMORY_ON) return FMU_OK;
        log_no_memory(ctx, p);
        return FMU_ERROR;
    }
    b->warned = 0;
    b->cand_ready = 0;
    if (p->memory != TERRAIN_MEMORY_ON) {
        table_free(ctx, &b->live);
        return FMU_OK;
    }
    if (!table_ready(ctx, &b->live, p) || !journal_ready(ctx, b, b->live.slots)) {
        table_free(ctx, &b->live);
        log_no_memory(ctx, p);
        return FMU_ERROR;
    }
    return FMU_OK;
}

static size_t tb_saved_size(FmuContext *ctx)
{
    Terrain *t = terrain_of(ctx);
    return t ? 4u + terrain_bytes(t) : 0u;
}

static void put_flags(unsigned char *p, unsigned x)
{
    p[0] = (unsigned char)x; p[1] = (unsigned char)(x >> 8);
    p[2] = (unsigned char)(x >> 16); p[3] = (unsigned char)(x >> 24);
}

static void tb_save(FmuContext *ctx, unsigned char *buf)
{
    TerrainBlock *b = terrain_block(ctx, 0);
    if (!b || !b->live.cells) return;
    put_flags(buf, b->warned ? TB_FLAG_CAP_WARNED : 0u);
    terrain_save(&b->live, buf + 4);
}

static FmuStatus tb_refuse(FmuContext *ctx, const char *why)
{
    fmu_log(ctx, FMU_ERROR, "logStatusError", "Tractor4WS state: %s", why);
    return FMU_ERROR;
}

/* ---- the soil map (soil.map; soil_map.h, docs/soil_map.md) ---------------------------------
 * Read at initialization from the file soil.map names (relative to the working directory),
 * its sets made from the soil.* values and checked as they are (their declared ranges, then
 * soil_check for both tire sizes); every error names the file, the line and what is wrong,
 * and fails the initialization (fmi2Error / fmi3Error). Kept in the model's block beside the
 * terrain memory, not in the FMU state: a state restored with the same soil.map and soil.*
 * values uses the map already read, one with others reads its own (a candidate, taken only
 * when the state is accepted). A soil.* value tuned in step mode makes the sets again from
 * the new values (soil_map_rebase), without reading the file. */

static FmuStatus map_refuse(FmuContext *ctx, const char *file, const SoilMapError *e)
{
    if (e->line > 0)
        fmu_log(ctx, FMU_ERROR, "logStatusError", "soil.map \"%s\", line %d: %s", file,
                e->line, e->text);
    else
        fmu_log(ctx, FMU_ERROR, "logStatusError", "soil.map \"%s\": %s", file, e->text);
    return FMU_ERROR;
}

/* The map in slot s is the one of file and the parameters p. */
static int map_matches(const MapSlot *s, const char *file, const TractorParams *p)
{
    return s->map && strcmp(s->file, file) == 0 && soil_map_has_base(s->map, &p->soil) &&
           soil_map_checked(s->map, p->front_width, p->front_radius, p->rear_width,
                            p->rear_radius);
}

/* Reads the file into m, on the base soil of p; 0, or -1 with *e. */
static int map_read(const char *file, const TractorParams *p, SoilMap *m, SoilMapError *e)
{
    char line[SOIL_MAP_LINE_MAX + 2];
    FILE *f = fopen(file, "r");
    if (!f) {
        e->line = 0;
        snprintf(e->text, sizeof e->text, "cannot be opened (%s; a relative name is taken "
                 "relative to the working directory)", strerror(errno));
        return -1;
    }
    soil_map_begin(m, &p->soil);
    while (fgets(line, sizeof line, f)) {
        size_t len = strlen(line);
        if (len == sizeof line - 1 && line[len - 1] != '\n' && !feof(f)) {
            e->line = m->lineno + 1;
            snprintf(e->text, sizeof e->text, "longer than %d characters", SOIL_MAP_LINE_MAX);
            fclose(f);
            return -1;
        }
        if (soil_map_line(m, line, len, e)) {
            fclose(f);
            return -1;
        }
    }
    fclose(f);
    return soil_map_end(m, e);
}

/* The value of every parameter a set gives within the declared range of the FMU's variable of
 * that name (as fmi2SetReal checks the FMU's own); 0, or -1 with *e. */
static int map_ranges(const SoilMap *m, SoilMapError *e)
{
    int k, j;
    unsigned i;
    for (k = 0; k < m->nsets; k++)
        for (j = 0; j < SOIL_MAP_KEY_COUNT; j++) {
            const FmuVarInfo *var = NULL;
            double x;
            if (!(m->given[k] & (1u << j))) continue;
            for (i = 0; i < FMU_NVARS && !var; i++)
                if (strcmp(FMU_VARS[i].name, SOIL_MAP_KEYS[j].name) == 0) var = &FMU_VARS[i];
            x = soil_map_key_value(&m->set[k], j);
            if (var && !(x >= var->min && x <= var->max)) {
                const char *unit = var->unit ? var->unit : "";
                e->line = m->set_line[k];
                snprintf(e->text, sizeof e->text, "soil set \"%s\": %s = %g %s is outside its "
                         "declared range [%g, %g] %s (the range of the FMU's own %s)",
                         m->name[k], var->name, x, unit, var->min, var->max, unit, var->name);
                return -1;
            }
        }
    return 0;
}

/* The map the values v give (soil.map, the soil.* values, the tire sizes), made ready in a
 * slot of the block: *out NULL with soil.map empty; the live slot's or the candidate slot's
 * map when it is already the one; else the candidate slot made again (from the live map by
 * soil_map_rebase when only soil.* changed, else read from the file) and checked. Logs why
 * and returns FMU_ERROR when it cannot be made. */
static FmuStatus map_prepare(FmuContext *ctx, const double *v, const SoilMap **out)
{
    const char *file = fmu_string(ctx, VR_soil_map);
    TractorParams p;
    TerrainBlock *b;
    SoilMapError e;
    MapSlot *c;
    *out = NULL;
    if (!file[0]) return FMU_OK;
    params_from(v, &p);
    b = terrain_block(ctx, 1);
    if (!b) {
        fmu_log(ctx, FMU_ERROR, "logStatusError", "soil.map \"%s\": out of memory", file);
        return FMU_ERROR;
    }
    if (map_matches(&b->map_live, file, &p)) { *out = b->map_live.map; return FMU_OK; }
    if (map_matches(&b->map_cand, file, &p)) { *out = b->map_cand.map; return FMU_OK; }
    c = &b->map_cand;
    if (!c->map) c->map = (SoilMap *)fmu_alloc(ctx, 1, sizeof(SoilMap));
    if (!c->map) {
        fmu_log(ctx, FMU_ERROR, "logStatusError", "soil.map \"%s\": out of memory (%u kB)",
                file, (unsigned)(sizeof(SoilMap) / 1000));
        return FMU_ERROR;
    }
    c->file[0] = '\0';   /* not a map of any file until it is checked */
    if (b->map_live.map && strcmp(b->map_live.file, file) == 0) {
        memcpy(c->map, b->map_live.map, sizeof(SoilMap));
        soil_map_rebase(c->map, &p.soil);
    } else if (map_read(file, &p, c->map, &e)) {
        c->map->checked = 0;
        return map_refuse(ctx, file, &e);
    }
    if (map_ranges(c->map, &e) || soil_map_check(c->map, p.front_width, p.front_radius,
                                                 p.rear_width, p.rear_radius, &e)) {
        c->map->checked = 0;
        return map_refuse(ctx, file, &e);
    }
    snprintf(c->file, sizeof c->file, "%s", file);
    *out = c->map;
    return FMU_OK;
}

/* The map m (map_prepare's) becomes the instance's: the candidate slot swapped in. */
static void map_use(FmuContext *ctx, const SoilMap *m)
{
    TerrainBlock *b = terrain_block(ctx, 0);
    MapSlot t;
    if (!b || !m || m != b->map_cand.map) return;
    t = b->map_live;
    b->map_live = b->map_cand;
    b->map_cand = t;
}

/* The instance's map for its values v (NULL: none), after validate accepted them. */
static const SoilMap *map_of(FmuContext *ctx, const double *v, FmuStatus *st)
{
    const SoilMap *m;
    TerrainBlock *b;
    *st = map_prepare(ctx, v, &m);
    map_use(ctx, m);
    b = terrain_block(ctx, 0);
    if (b && *st < FMU_ERROR) {
        b->map_used = m;
        b->map_stale = 0;
    }
    return m;
}

/* The map of a doStep or an output update: the one found last (initialize, a restored state),
 * found again only after a parameter changed (parameters_changed; validate made it ready),
 * so that a step does not look up soil.map's text (a walk of the variable table). */
static const SoilMap *map_current(FmuContext *ctx, const double *v, FmuStatus *st)
{
    TerrainBlock *b = terrain_block(ctx, 0);
    *st = FMU_OK;
    if (!b) return NULL;   /* no block: soil.map empty (a map makes one at initialization) */
    if (b->map_stale) return map_of(ctx, v, st);
    return b->map_used;
}

/* A candidate state's memory for its values v: none with terrain.memory = off (and then no
 * bytes), else its table loaded by terrain_load, which checks every cell. */
static FmuStatus tb_check(FmuContext *ctx, const double *v, const unsigned char *buf, size_t n)
{
    TractorParams tp;
    const TerrainParams *p = &tp.terrain;
    TerrainBlock *b;
    const char *why;
    unsigned flags;
    const SoilMap *map;
    if (map_prepare(ctx, v, &map) >= FMU_ERROR) return FMU_ERROR;   /* the state's soil map */
    b = terrain_block(ctx, 0);
    if (b) b->map_check = map;
    params_from(v, &tp);
    if (p->memory != TERRAIN_MEMORY_ON) {
        if (n) return tb_refuse(ctx, "terrain memory in a state with terrain.memory = off");
        b = terrain_block(ctx, 0);
        if (!b) return FMU_OK;   /* none, and none to take */
        table_free(ctx, &b->cand);
        b->cand_warned = 0;
        b->cand_ready = 1;
        return FMU_OK;
    }
    why = terrain_check(p);
    if (why) return tb_refuse(ctx, why);
    b = terrain_block(ctx, 1);
    if (!b) return tb_refuse(ctx, "out of memory for its terrain memory");
    b->cand_ready = 0;
    if (!table_ready(ctx, &b->cand, p) || !journal_ready(ctx, b, b->cand.slots)) {
        table_free(ctx, &b->cand);
        log_no_memory(ctx, p);
        return FMU_ERROR;
    }
    flags = 0;
    if (n) {   /* else a state saved before the memory was made: an empty memory */
        if (n < 8) return tb_refuse(ctx, "terrain memory: truncated");
        flags = (unsigned)buf[0] | (unsigned)buf[1] << 8 | (unsigned)buf[2] << 16 |
                (unsigned)buf[3] << 24;
        if (flags & ~TB_FLAG_CAP_WARNED) return tb_refuse(ctx, "terrain memory: corrupt flags");
        why = terrain_load(&b->cand, buf + 4, n - 4);
        if (why) return tb_refuse(ctx, why);
    }
    b->cand_warned = (flags & TB_FLAG_CAP_WARNED) != 0;
    b->cand_ready = 1;
    return FMU_OK;
}

/* The checked candidate becomes the memory; the old table is kept as the next candidate's. */
static void tb_take(FmuContext *ctx)
{
    TerrainBlock *b = terrain_block(ctx, 0);
    Terrain t;
    if (b) {   /* the accepted state's soil map */
        map_use(ctx, b->map_check);
        b->map_used = b->map_check;
        b->map_stale = 0;
    }
    if (!b || !b->cand_ready) return;
    t = b->live;
    b->live = b->cand;
    b->cand = t;
    b->live.journal = NULL;
    b->cand.journal = NULL;
    b->warned = b->cand_warned;
    b->cand_ready = 0;
}

static void tb_step_begin(FmuContext *ctx)
{
    TerrainBlock *b = terrain_block(ctx, 0);
    if (!b || !b->live.cells) return;
    terrain_journal_begin(&b->live, &b->journal);
    b->warned_at_begin = b->warned;
}

static void tb_step_undo(FmuContext *ctx)
{
    TerrainBlock *b = terrain_block(ctx, 0);
    if (!b || !b->live.cells) return;
    terrain_journal_undo(&b->live);
    b->warned = b->warned_at_begin;
}

static void tb_release(FmuContext *ctx)
{
    TerrainBlock *b = terrain_block(ctx, 0);
    if (!b) return;
    table_free(ctx, &b->live);
    table_free(ctx, &b->cand);
    fmu_free(ctx, b->map_live.map);
    fmu_free(ctx, b->map_cand.map);
    fmu_free(ctx, b->journal.slot);
    fmu_free(ctx, b->journal.old);
    fmu_free(ctx, b->journal.mark);
    fmu_free(ctx, b);
    *fmu_block(ctx) = NULL;
}

static const FmuModelBlock TERRAIN_BLOCK = {
    tb_saved_size, tb_save, tb_check, tb_take, tb_step_begin, tb_step_undo, tb_release
};

/* The cap of terrain.maxCells reached (the farthest half forgotten): said once per run. */
static FmuStatus note_terrain_cap(FmuContext *ctx, Terrain *t, double time)
{
    TerrainBlock *b = terrain_block(ctx, 0);
    if (!t || !terrain_take_events(t) || !b || b->warned) return FMU_OK;
    b->warned = 1;
    fmu_log(ctx, FMU_WARNING, "logStatusWarning",
            "t = %.6g s: the terrain memory reached terrain.maxCells = %u cells: the half of "
            "the cells farthest from the tractor was forgotten, as it will be each time the "
            "cap is reached again (said once); the run goes on. A larger terrain.maxCells "
            "keeps more of the field", time, (unsigned)t->max_cells);
    return FMU_WARNING;
}

/* terrain.cellCount */
static void cells_to(FmuContext *ctx, double *v)
{
    const Terrain *t = terrain_of(ctx);
    v[VR_terrain_cellCount] = t ? (double)t->count : 0.0;
}

static void inputs_from(const double *v, TractorInputs *in)
{
    in->steering_wheel_angle = v[VR_steeringWheelAngle];
    in->nominal_speed = v[VR_nominalSpeed];
    in->hitch_force_x = v[VR_hitch_forceX];
    in->hitch_force_y = v[VR_hitch_forceY];
}

/* The tire.<w>.* outputs of one wheel, each at its own value reference by name (the
 * generated FMU_TIRE_OUTPUTS table of Tractor4WS_vars.h): a quantity added to the XML takes
 * new value references at its end and every other output keeps its own. */
static void tire_to(double *v, const FmuTireOutputs *vr, const TireOutputs *t)
{
    v[vr->steerAngle] = t->steer_angle;
    v[vr->sideSlipAngle] = t->side_slip_angle;
    v[vr->slip] = t->slip;
    v[vr->normalLoad] = t->normal_load;
    v[vr->thrust] = t->thrust;
    v[vr->rollingResistance] = t->rolling_resistance;
    v[vr->tractiveForce] = t->tractive_force;
    v[vr->lateralForce] = t->lateral_force;
    v[vr->sinkage] = t->sinkage;
    v[vr->entryAngle] = t->entry_angle;
    v[vr->exitAngle] = t->exit_angle;
    v[vr->torque] = t->torque;
    v[vr->deflection] = t->deflection;
    v[vr->contactLength] = t->contact_length;
    v[vr->meanGroundPressure] = t->mean_ground_pressure;
    v[vr->rutDepth] = t->rut_depth;
    v[vr->traffickedFraction] = t->trafficked_fraction;
}

/* The XML's wheels tire.fl, fr, rl, rr are the physics' TIRE_FL ... TIRE_RR (tractor.h),
 * checked at compile time so that a reordered XML fails the build instead of mislabelling. */
typedef char tire_wheels_match[((int)FMU_TIRE_MEMBERS == (int)TIRE_COUNT
                                && (int)FMU_TIRE_FL == (int)TIRE_FL
                                && (int)FMU_TIRE_FR == (int)TIRE_FR
                                && (int)FMU_TIRE_RL == (int)TIRE_RL
                                && (int)FMU_TIRE_RR == (int)TIRE_RR) ? 1 : -1];

static void outputs_to(double *v, const TractorOutputs *o)
{
    int k;
    v[VR_speed] = o->speed;
    v[VR_sideSlipAngle] = o->side_slip_angle;
    v[VR_yawRate] = o->yaw_rate;
    v[VR_turningRadius] = o->turning_radius;
    v[VR_turningCentre_x] = o->turning_centre_x;
    v[VR_turningCentre_y] = o->turning_centre_y;
    v[VR_acceleration_x] = o->acceleration_x;
    v[VR_acceleration_y] = o->acceleration_y;
    v[VR_position_x] = o->position_x;
    v[VR_position_y] = o->position_y;
    v[VR_heading] = o->heading;
    v[VR_pto_x] = o->pto_x;
    v[VR_pto_y] = o->pto_y;
    v[VR_hitch_velocityX] = o->hitch_velocity_x;
    v[VR_hitch_velocityY] = o->hitch_velocity_y;
    for (k = 0; k < TIRE_COUNT; k++)
        tire_to(v, &FMU_TIRE_OUTPUTS[k], &o->tire[k]);
    for (k = 0; k < TIRE_COUNT; k++)   /* the soil map's set under each wheel (0: none) */
        v[FMU_TIRE_OUTPUTS[k].soilIndex] = (double)o->soil_index[k];
    v[VR_derivative_speed] = o->speed_dot;
    v[VR_derivative_sideSlipAngle] = o->side_slip_angle_dot;
    v[VR_derivative_yawRate] = o->yaw_rate_dot;
    v[VR_force_x] = o->force_x;
    v[VR_force_y] = o->force_y;
    v[VR_moment_z] = o->moment_z;
    v[VR_status_wheelLiftOff] = (o->status & PHYS_WHEEL_LIFTED) ? 1.0 : 0.0;
    v[VR_status_equalTorqueFallback] = (o->status & PHYS_FALLBACK_EITHER) ? 1.0 : 0.0;
    v[VR_status_slipSaturated] = (o->status & PHYS_SLIP_SATURATED) ? 1.0 : 0.0;
}

static FmuStatus validate(FmuContext *ctx, const double *v)
{
    TractorParams p;
    const char *why;
    params_from(v, &p);
    why = terrain_check(&p.terrain);
    if (why) {   /* the terrain memory's cross-variable rule (k_0 + A_u > 0) */
        fmu_log(ctx, FMU_ERROR, "logStatusError",
                "inconsistent parameters: %s (soil.reloadK0 = %g Pa/m, soil.reloadAu = %g "
                "Pa/m2)", why, p.terrain.k0, p.terrain.Au);
        return FMU_ERROR;
    }
    why = tractor_validate(&p);
    if (why && strncmp(why, "soil.", 5) == 0) {   /* the soil against both tire sizes */
        char soil[SOIL_DESCRIBE_SIZE];
        fmu_log(ctx, FMU_ERROR, "logStatusError",
                "inconsistent parameters: %s (%s; tire.front.radius = %g m, tire.front.width = "
                "%g m, tire.rear.radius = %g m, tire.rear.width = %g m)", why,
                soil_describe(&p.soil, soil, sizeof soil), p.front_radius, p.front_width,
                p.rear_radius, p.rear_width);
        return FMU_ERROR;
    }
    if (why && strncmp(why, "wheel.", 6) == 0) {   /* the wheel-soil law's options */
        char wheel[WHEEL_OPTIONS_DESCRIBE_SIZE];
        fmu_log(ctx, FMU_ERROR, "logStatusError", "inconsistent parameters: %s (%s)", why,
                wheel_options_describe(&p.wheel, wheel, sizeof wheel));
        return FMU_ERROR;
    }
    if (why) {
        fmu_log(ctx, FMU_ERROR, "logStatusError", "inconsistent parameters: %s", why);
        return FMU_ERROR;
    }
    {   /* the soil map: read (once) and its sets checked as the soil.* values are */
        const SoilMap *map;
        return map_prepare(ctx, v, &map);
    }
}

/* The steering lock, with the value, the limit and the unit: a value far beyond any steering
 * wheel (more than two turns) was most likely meant in degrees, so then say how to pass
 * degrees. */
static void log_steer_lock(FmuContext *ctx, const double *v, double t)
{
    const double deg = 57.29577951308232;
    double x = v[VR_steeringWheelAngle], lock = v[VR_steering_lock];
    if (fabs(x) > 4.0 * 3.14159265358979323846)
        fmu_log(ctx, FMU_WARNING, "logStatusWarning",
                "t = %.6g s: steeringWheelAngle = %.6g rad (%.6g deg) is beyond steering.lock "
                "%.4g rad (%.6g deg): the lock is used; values are in rad (fmpy takes degrees "
                "as (%.6g, \"deg\"))", t, x, x * deg, lock, lock * deg, x);
    else
        fmu_log(ctx, FMU_WARNING, "logStatusWarning",
                "t = %.6g s: steeringWheelAngle = %.6g rad (%.6g deg) is beyond steering.lock "
                "%.4g rad (%.6g deg): the lock is used", t, x, x * deg, lock, lock * deg);
}

/* The status bits of one call as log messages (status_notes.h). A condition is logged when its
 * episode starts (the bit appears) and again only after it has ended, not at every step. */
static FmuStatus report(FmuContext *ctx, ModelState *m, unsigned status, double t,
                        const double *v)
{
    FmuStatus worst = FMU_OK;
    size_t k;
    for (k = 0; k < STATUS_NOTE_COUNT; k++) {
        const StatusNote *n = &STATUS_NOTES[k];
        if (!(status & n->bit)) continue;
        /* errors are reported every time; conditions once per episode */
        if (n->status < FMU_ERROR && (m->logged & n->bit)) continue;
        if (n->bit == PHYS_STEER_LOCK && v && isfinite(t))
            log_steer_lock(ctx, v, t);
        else if (isfinite(t))
            fmu_log(ctx, n->status, status_note_category(n), "t = %.6g s: %s", t, n->text);
        else
            fmu_log(ctx, n->status, status_note_category(n), "%s", n->text);
        if (n->status > worst) worst = n->status;
    }
    m->logged = status & ~(unsigned)(PHYS_BAD_PARAMS | PHYS_INVALID);
    return worst;
}

static FmuStatus initialize(FmuContext *ctx, double *v, void *state, double t0)
{
    ModelState *m = (ModelState *)state;
    TractorParams p;
    TractorInputs in;
    TractorOutputs out;
    unsigned status;
    unsigned logged = m->logged;   /* initialize runs again at exitInitializationMode: a
                                      condition it already reported is not reported twice */
    int rut_warned = m->rut_warned;
    FmuStatus mapped;
    const SoilMap *map = map_of(ctx, v, &mapped);   /* validate read and checked it */
    if (mapped >= FMU_ERROR) return mapped;
    params_from(v, &p);
    inputs_from(v, &in);
    memset(m, 0, sizeof *m);
    m->logged = logged;
    m->rut_warned = rut_warned;
    note_rut_recovery(ctx, m, &p);
    (void)tractor_configure(&m->tractor, &p);   /* refused: tractor_init says PHYS_BAD_PARAMS */
    status = tractor_init_field(&m->tractor, map, &in, &out);
    if (status & PHYS_BAD_PARAMS) return report(ctx, m, status, t0, v);
    if (terrain_start(ctx, &p.terrain) >= FMU_ERROR) return FMU_ERROR;   /* an empty field */
    outputs_to(v, &out);
    cells_to(ctx, v);
    return report(ctx, m, status, t0, v);
}

static FmuStatus update_outputs(FmuContext *ctx, double *v, void *state)
{
    ModelState *m = (ModelState *)state;
    TractorInputs in;
    TractorOutputs out;
    unsigned status;
    FmuStatus mapped;
    const SoilMap *map = map_current(ctx, v, &mapped);
    if (mapped >= FMU_ERROR) return mapped;
    inputs_from(v, &in);
    status = tractor_outputs_field(&m->tractor, terrain_of(ctx), map, &in, &out);
    if (status & (PHYS_BAD_PARAMS | PHYS_INVALID)) return report(ctx, m, status, NAN, v);
    outputs_to(v, &out);
    cells_to(ctx, v);
    return FMU_OK;   /* conditions are reported by the step that meets them */
}

/* The work of one doStep is bounded, so that no doStep takes more than about a second of
 * CPU on a desktop machine, for any parameter values in their declared ranges and any input
 * (docs/conformance.md, "The work bound"). Two checks:
 *  - at once, before anything is computed: ceil(h / solver.stepSize) internal steps times
 *    what one ordinary step costs (CONSISTENT_SCHEME_COST for the consistent scheme,
 *    WONG_REECE_COST under wheel.stressModel = wongReece) beyond MAX_STEPS_PER_DOSTEP steps
 *    of the default step (a communication step of 1e300 s returns at once);
 *  - while computing, the work actually done (tractor_advance_bounded): every wheel-soil
 *    evaluation of every solve (stability sub-steps, stage evaluations, solve iterations)
 *    and every step taken, weighted by the cost of one evaluation (WONG_REECE_COST under
 *    wongReece), beyond MAX_WORK_PER_DOSTEP units (a unit is one evaluation with the paper
 *    stresses, measured about 1 us on this machine).
 * Beyond either the step is discarded with the state untouched (fmi2Discard / fmi3Discard,
 * logged with the largest step that fits), so a master retries with shorter steps; the
 * largest step that fits is computed from the work it did, which a retry repeats. */
#define MAX_STEPS_PER_DOSTEP 1.0e5
#define CONSISTENT_SCHEME_COST 3.5
#define WONG_REECE_COST 30.0
#define MAX_WORK_PER_DOSTEP 8.0e5
#define WORK_RETRY_MARGIN 0.9   /* the suggested step: this share of what fitted */

/* Bounds of a physical state of this tractor (runaway detection, item "outputs that are no
 * longer physical are an error"): far beyond anything the declared inputs can produce
 * (nominalSpeed <= 10 m/s), far below where the arithmetic fails. */
#define RUNAWAY_SPEED_MAX 50.0          /* m/s: 5 x the largest nominalSpeed */
#define RUNAWAY_YAW_RATE_MAX 100.0      /* rad/s: 16 turns a second */
#define RUNAWAY_ACCELERATION_MAX 1000.0 /* m/s^2, about 100 g */
#define RUNAWAY_POSITION_MAX 1.0e8      /* m: 1e9 s at 10 m/s is 1e10 m, but no field is 1e5 km */

/* 1 when the outputs in v describe a physical state, else 0 with the first one that does
 * not logged (its name, value, bound and unit). */
static int check_physical(FmuContext *ctx, const double *v, double t)
{
    static const struct { unsigned vr; const char *name; double max; const char *unit; } B[] = {
        { VR_speed, "speed", RUNAWAY_SPEED_MAX, "m/s" },
        { VR_yawRate, "yawRate", RUNAWAY_YAW_RATE_MAX, "rad/s" },
        { VR_acceleration_x, "acceleration.x", RUNAWAY_ACCELERATION_MAX, "m/s2" },
        { VR_acceleration_y, "acceleration.y", RUNAWAY_ACCELERATION_MAX, "m/s2" },
        { VR_position_x, "position.x", RUNAWAY_POSITION_MAX, "m" },
        { VR_position_y, "position.y", RUNAWAY_POSITION_MAX, "m" },
    };
    size_t k;
    for (k = 0; k < sizeof B / sizeof B[0]; k++) {
        double x = v[B[k].vr];
        if (!(fabs(x) <= B[k].max)) {
            fmu_log(ctx, FMU_ERROR, "logStatusError",
                    "t = %.6g s: %s = %g %s is beyond the physical bound |%s| <= %g %s: the "
                    "state ran away (the parameters are beyond what the model computes); the "
                    "step is rejected", t, B[k].name, x, B[k].unit, B[k].name, B[k].max,
                    B[k].unit);
            return 0;
        }
    }
    return 1;
}

/* The cost of one wheel-soil evaluation of these parameters, in work units. */
static double eval_cost(const TractorParams *p)
{
    return p->wheel.stress_model == STRESS_WONG_REECE ? WONG_REECE_COST : 1.0;
}

static FmuStatus do_step(FmuContext *ctx, double *v, void *state, double t, double h)
{
    ModelState *m = (ModelState *)state;
    const TractorParams *p = &m->tractor.params;   /* as configured (parameters_changed) */
    TractorInputs in;
    TractorOutputs out;
    Terrain *terrain = terrain_of(ctx);   /* NULL with terrain.memory = off */
    unsigned status;
    double cost, steps, done;   /* budget units per internal step, internal steps, time done */
    FmuStatus cap, mapped;
    const SoilMap *map = map_current(ctx, v, &mapped);   /* NULL with soil.map empty */
    if (mapped >= FMU_ERROR) return mapped;
    inputs_from(v, &in);
    if (!m->tractor.configured)   /* the layer validated the parameters: never here */
        return report(ctx, m, PHYS_BAD_PARAMS, t + h, v);
    cost = (p->scheme == TRACTOR_SCHEME_CONSISTENT ? CONSISTENT_SCHEME_COST : 1.0) *
           eval_cost(p);
    steps = ceil(h / p->step_size);
    if (!(steps * cost <= MAX_STEPS_PER_DOSTEP)) {
        fmu_log(ctx, FMU_WARNING, "logStatusWarning",
                "t = %.6g s: a communication step of %g s is %g internal steps of "
                "solver.stepSize %g s, more work than one doStep may take (%g steps of the "
                "default paper scheme, about half a second; one step of these parameters "
                "counts %g): not computed, use communication steps of at most %g s", t, h,
                steps, p->step_size, MAX_STEPS_PER_DOSTEP, cost,
                p->step_size * floor(MAX_STEPS_PER_DOSTEP / cost));
        return FMU_DISCARD;
    }
    status = tractor_advance_field(&m->tractor, terrain, map, &in, h, p->step_size,
                                   eval_cost(p), MAX_WORK_PER_DOSTEP, &done, &out);
    if (done < h) {   /* stopped at the work bound: the layer puts the state back */
        double fit = p->step_size * floor(WORK_RETRY_MARGIN * done / p->step_size);
        if (fit < p->step_size) fit = p->step_size;
        fmu_log(ctx, FMU_WARNING, "logStatusWarning",
                "t = %.6g s: a communication step of %g s is more work than one doStep may "
                "take (%g work units, about a second; the bound was reached after %g s of "
                "internal steps of solver.stepSize %g s, stiff dynamics split them into "
                "sub-steps): not computed, use communication steps of at most %g s", t, h,
                MAX_WORK_PER_DOSTEP, done, p->step_size, fit);
        return FMU_DISCARD;
    }
    if (status & (PHYS_BAD_PARAMS | PHYS_INVALID)) return report(ctx, m, status, t + h, v);
    outputs_to(v, &out);
    cells_to(ctx, v);
    if (!check_physical(ctx, v, t + h)) return FMU_ERROR;   /* the layer restores the state */
    cap = note_terrain_cap(ctx, terrain, t + h);
    {
        FmuStatus st = report(ctx, m, status, t + h, v);
        return st > cap ? st : cap;
    }
}

/* A model state from outside (fmi2SetFMUstate / fmi2DeSerializeFMUstate): every field of
 * the working data is checked against what the physics writes: the dynamic state finite and
 * physical, every warm start of every wheel and axle in its domain, the step-stability
 * fields (rate, its last point and inputs) finite and bounded, the flags 0 or 1, the step
 * counter with headroom; the configuration is derived again from the state's values v
 * (tractor_restore), and a cached evaluation is checked against a new one at its own key
 * (dropped when they differ: then the next call computes it). */
#define STATE_RATE_F_MAX 1.0e12   /* |derivative| of a stored rate point, far beyond any */
#define CACHE_REL_TOL 1.0e-3      /* a cached evaluation against a new one: the solves'
                                     tolerance is 1e-9 relative, their warm start differs */

static const char *check_dynamics(const TractorState *st)
{
    double dyn[8];
    int k;
    dyn[0] = st->V; dyn[1] = st->beta; dyn[2] = st->omega; dyn[3] = st->X; dyn[4] = st->Y;
    dyn[5] = st->psi; dyn[6] = st->ax; dyn[7] = st->ay;
    for (k = 0; k < 8; k++)
        if (!isfinite(dyn[k])) return "a non-finite speed, angle, position or acceleration";
    if (!(fabs(st->V) <= RUNAWAY_SPEED_MAX))   /* V is signed: reverse gear */
        return "|speed| beyond 50 m/s";
    if (!(fabs(st->omega) <= RUNAWAY_YAW_RATE_MAX)) return "|yawRate| beyond 100 rad/s";
    if (!(fabs(st->beta) <= 3.2)) return "|sideSlipAngle| beyond pi";
    if (!(fabs(st->X) <= RUNAWAY_POSITION_MAX && fabs(st->Y) <= RUNAWAY_POSITION_MAX))
        return "a position beyond 1e8 m";
    if (!(fabs(st->ax) <= RUNAWAY_ACCELERATION_MAX && fabs(st->ay) <= RUNAWAY_ACCELERATION_MAX))
        return "an acceleration beyond 1000 m/s2";
    return NULL;
}

/* The warm starts: per axle the left slip (NaN: none; else a clamped slip), the secant slope
 * (>= 0) and the fallback flag; per wheel the entry angle (0: none; else in [0, pi]). */
static const char *check_warm_start(const TractorState *st)
{
    int k;
    for (k = 0; k < 2; k++) {
        double i = st->slip_guess[k];
        if (!(isnan(i) || (i >= WS_SLIP_MIN && i <= WS_SLIP_MAX)))
            return k == 0 ? "a corrupt slip-solve warm start (front slip)"
                          : "a corrupt slip-solve warm start (rear slip)";
        if (!(isfinite(st->slip_slope[k]) && st->slip_slope[k] >= 0.0))
            return k == 0 ? "a corrupt slip-solve warm start (front slope)"
                          : "a corrupt slip-solve warm start (rear slope)";
        if (st->fallback_last[k] != 0 && st->fallback_last[k] != 1)
            return k == 0 ? "a corrupt slip-solve warm start (front fallback flag)"
                          : "a corrupt slip-solve warm start (rear fallback flag)";
    }
    for (k = 0; k < TIRE_COUNT; k++)
        if (!(st->theta1_guess[k] >= 0.0 && st->theta1_guess[k] <= 3.2))
            return "a corrupt sinkage warm start (an entry angle outside [0, pi])";
    for (k = 0; k < TIRE_COUNT; k++) {
        const WheelEquilibrium *e = &st->slip_equilibrium[k];
        if (!(e->theta1 >= 0.0 && e->theta1 <= 3.2))
            return "a corrupt sinkage warm start (an entry angle at the slip outside [0, pi])";
        if (!(e->i >= WS_SLIP_MIN && e->i <= WS_SLIP_MAX))
            return "a corrupt sinkage warm start (a slip outside [-50, 1])";
        if (!(e->W >= 0.0 && e->W < HUGE_VAL))
            return "a corrupt sinkage warm start (a load not finite or negative)";
        if (!(e->slope >= 0.0 && e->slope <= 50.0))
            return "a corrupt sinkage warm start (a load-sinkage slope outside [0, 50])";
        if (!(fabs(e->dslip) <= 100.0))
            return "a corrupt sinkage warm start (a sinkage-slip slope beyond 100)";
    }
    return NULL;
}

/* Step stability (tractor.h): the rate in [0, TRACTOR_RATE_MAX], the point it was measured
 * at a state of this tractor, the derivatives and inputs there finite. */
static const char *check_stability(const TractorState *st)
{
    int k;
    if (st->rate_valid != 0 && st->rate_valid != 1) return "a corrupt step-stability flag";
    if (!(st->stiffness >= 0.0 && st->stiffness <= TRACTOR_RATE_MAX))
        return "a step-stability rate outside [0, 1e7] 1/s";
    if (!(fabs(st->rate_y[0]) <= RUNAWAY_SPEED_MAX && fabs(st->rate_y[1]) <= 3.2 &&
          fabs(st->rate_y[2]) <= RUNAWAY_YAW_RATE_MAX))
        return "a step-stability point beyond the physical state";
    for (k = 0; k < 3; k++)
        if (!(fabs(st->rate_f[k]) <= STATE_RATE_F_MAX))
            return "a step-stability derivative non-finite or beyond 1e12";
    for (k = 0; k < 4; k++)
        if (!isfinite(st->rate_inputs[k])) return "non-finite step-stability inputs";
    return NULL;
}

static const char *check_counters(const TractorState *st)
{
    if ((st->cache_valid != 0 && st->cache_valid != 1) ||
        (st->configured != 0 && st->configured != 1))
        return "corrupt flags";
    if (!(st->steps >= 0 && st->steps <= TRACTOR_STEPS_MAX))
        return "a step counter outside [0, 2^53]";
    return NULL;
}

static int close_to(double a, double b, double scale)
{
    return fabs(a - b) <= CACHE_REL_TOL * (fabs(b) + scale);
}

/* The cached evaluation against a new one at its key (the inputs and state it claims to be
 * for), on a copy: 1 when every force, load, angle and slip agrees within CACHE_REL_TOL. */
static int cache_is_evaluation(const TractorState *st, Terrain *terrain, const SoilMap *map)
{
    TractorState copy;   /* on the stack: every instance may run on its own thread */
    TractorInputs in;
    TractorOutputs out;
    const double force = st->params.mass * 9.80665, torque = force * 2.0;
    int w;
    memcpy(&copy, st, sizeof copy);
    copy.cache_valid = 0;
    in.steering_wheel_angle = st->cache_key_inputs[0];
    in.nominal_speed = st->cache_key_inputs[1];
    in.hitch_force_x = st->cache_key_inputs[2];
    in.hitch_force_y = st->cache_key_inputs[3];
    (void)tractor_outputs_field(&copy, terrain, map, &in, &out);
    if (!(close_to(st->cache.force_x, copy.cache.force_x, force) &&
          close_to(st->cache.force_y, copy.cache.force_y, force) &&
          close_to(st->cache.moment_z, copy.cache.moment_z, torque)))
        return 0;
    for (w = 0; w < TIRE_COUNT; w++) {
        const TireOutputs *a = &st->cache.tire[w], *b = &copy.cache.tire[w];
        if (!(close_to(a->normal_load, b->normal_load, force) &&
              close_to(a->thrust, b->thrust, force) &&
              close_to(a->rolling_resistance, b->rolling_resistance, force) &&
              close_to(a->tractive_force, b->tractive_force, force) &&
              close_to(a->lateral_force, b->lateral_force, force) &&
              close_to(a->torque, b->torque, torque) &&
              close_to(a->steer_angle, b->steer_angle, 1.0) &&
              close_to(a->side_slip_angle, b->side_slip_angle, 1.0) &&
              close_to(a->slip, b->slip, 1.0) && close_to(a->sinkage, b->sinkage, 0.1) &&
              close_to(a->entry_angle, b->entry_angle, 1.0) &&
              close_to(a->exit_angle, b->exit_angle, 1.0) &&
              close_to(a->transition_angle, b->transition_angle, 1.0) &&
              close_to(a->long_velocity, b->long_velocity, 1.0) &&
              close_to(a->circ_speed, b->circ_speed, 1.0)))
            return 0;
    }
    return 1;
}

/* The memory of the candidate state check_state works on: the block check before it loaded
 * it (NULL: none, terrain.memory = off). */
static Terrain *candidate_terrain(FmuContext *ctx)
{
    TerrainBlock *b = terrain_block(ctx, 0);
    return b && b->cand_ready && b->cand.cells ? &b->cand : NULL;
}

/* The soil map of the candidate state check_state works on (the block check made it ready;
 * NULL: none, soil.map empty). */
static const SoilMap *candidate_map(FmuContext *ctx)
{
    TerrainBlock *b = terrain_block(ctx, 0);
    return b ? b->map_check : NULL;
}

static FmuStatus check_state(FmuContext *ctx, const double *v, void *state)
{
    ModelState *m = (ModelState *)state;
    TractorState *st = &m->tractor;
    TractorParams p;
    const char *why = check_dynamics(st);
    int k;
    if (!why) why = check_warm_start(st);
    if (!why) why = check_stability(st);
    if (!why) why = check_counters(st);
    for (k = 0; k < 4 && !why && st->cache_valid; k++)
        if (!isfinite(st->cache_key_inputs[k])) why = "a non-finite cache key";
    if (why) {
        fmu_log(ctx, FMU_ERROR, "logStatusError", "Tractor4WS state: %s", why);
        return FMU_ERROR;
    }
    /* The configuration it carries (parameters, geometry, steering set-up) is not trusted:
     * taken again from v, validated and derived. The rest of the dynamic state stays: a
     * state this FMU made has it from exactly these values (every set of a parameter
     * reconfigured it), so a restored state continues bit for bit and is bitwise the state
     * that was saved. Values that fail validation (possible only before initialization is
     * over) leave it unconfigured: initialize configures it. */
    params_from(v, &p);
    (void)tractor_restore(st, &p);
    /* The evaluation cache is kept only when it is the evaluation at its key, with these
     * parameters; else dropped (computed again when next needed). */
    if (st->cache_valid &&
        (!st->configured || !cache_is_evaluation(st, candidate_terrain(ctx),
                                                 candidate_map(ctx)))) {
        if (st->configured)
            fmu_log(ctx, FMU_OK, "logEvents", "Tractor4WS state: its cached forces are not "
                    "those of its state: dropped, computed again");
        st->cache_valid = 0;
    }
    return FMU_OK;
}

/* A set changed a parameter (fmu_model.h): configure the tractor with the new values, once;
 * the evaluation cache goes. Inconsistent values leave it unconfigured: the layer refuses
 * to step or compute outputs until they are consistent (its validate), and the set that
 * makes them so configures it. */
static void parameters_changed(FmuContext *ctx, const double *v, void *state)
{
    ModelState *m = (ModelState *)state;
    TractorParams p;
    TerrainBlock *b = terrain_block(ctx, 0);
    params_from(v, &p);
    (void)tractor_configure(&m->tractor, &p);
    if (b) b->map_stale = 1;   /* the map is found again for the new values (map_current) */
}

const FmuModelDef FMU_MODEL = {
    FMU_MODEL_IDENTITY,
    sizeof(ModelState),
    validate,
    initialize,
    update_outputs,
    do_step,
    check_state,
    parameters_changed,
    &TERRAIN_BLOCK
};
