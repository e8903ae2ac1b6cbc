"""The operators: Simulate with oba (modal: the interface stays responsive,
progress in the status bar, Esc cancels) and Clear oba keyframes."""
import bpy

from . import job as job_module
from . import keyframes, properties, runner


def report_lines(operator, report):
    """The export's report as Blender reports, and on the console."""
    for level, message in report.lines():
        print(f"oba: {level.lower()}: {message}")
        operator.report({level}, message)


def report_failure(operator, error):
    """A job that did not start: what the export found, then why."""
    if getattr(error, "report", None) is not None:
        report_lines(operator, error.report)
    operator.report({'ERROR'}, str(error))


def report_done(operator, job):
    for name in job.missing:
        operator.report({'WARNING'}, f"oba: '{name}' is gone from the scene: not keyed")
    operator.report({'INFO'}, f"oba: {job.keyed} objects keyed on frames "
                              f"{job.exported.frame_start}-{job.exported.frame_end}")


class OBA_OT_simulate(bpy.types.Operator):
    """Simulate the Rigid Body World's objects with oba and key them on every frame of the range"""
    bl_idname = "oba.simulate"
    bl_label = "Simulate with oba"
    bl_options = {'REGISTER', 'UNDO'}  # the keys are one undo step; a cancelled run leaves none

    _timer = None
    _job = None
    busy = False  # one run at a time: the button is greyed out while oba runs

    @classmethod
    def poll(cls, context):
        return not cls.busy and context.scene is not None and context.scene.rigidbody_world is not None

    def _start(self, context):
        oba = runner.find_oba(bpy.path.abspath(properties.oba_path(context)))
        props = context.scene.oba
        out_dir = bpy.path.abspath(props.output_dir) if props.output_dir else ""
        return job_module.SimulationJob(context.scene, context.evaluated_depsgraph_get(), oba, out_dir=out_dir,
                                        **job_module.scene_options(props))

    def execute(self, context):
        # Without a window (a script, blender -b): the whole job at once.
        try:
            job = self._start(context)
            report_lines(self, job.report)
            job.run_to_end()
        except (job_module.JobError, runner.ObaError) as e:
            report_failure(self, e)
            return {'CANCELLED'}
        report_done(self, job)
        return {'FINISHED'}

    def invoke(self, context, event):
        try:
            self._job = self._start(context)
        except (job_module.JobError, runner.ObaError) as e:
            report_failure(self, e)
            return {'CANCELLED'}
        report_lines(self, self._job.report)
        OBA_OT_simulate.busy = True
        wm = context.window_manager
        self._timer = wm.event_timer_add(0.2, window=context.window)
        wm.progress_begin(0, 100)
        wm.modal_handler_add(self)
        context.workspace.status_text_set("oba: starting (Esc cancels)")
        return {'RUNNING_MODAL'}

    def _end(self, context):
        OBA_OT_simulate.busy = False
        wm = context.window_manager
        wm.event_timer_remove(self._timer)
        wm.progress_end()
        context.workspace.status_text_set(None)

    def modal(self, context, event):
        if event.type == 'ESC':
            self._job.cancel()
            self._end(context)
            self.report({'WARNING'}, "oba: cancelled; nothing was changed")
            return {'CANCELLED'}
        if event.type != 'TIMER':
            return {'PASS_THROUGH'}
        if self._job.poll() is None:
            run = self._job.run
            context.window_manager.progress_update(int(100 * self._job.progress()))
            context.workspace.status_text_set(
                f"oba: frame {run.frames_done}/{run.frames_total or self._job.exported.frames} (Esc cancels)")
            return {'RUNNING_MODAL'}
        self._end(context)
        try:
            self._job.finish()
        except (job_module.JobError, runner.ObaError) as e:
            self.report({'ERROR'}, str(e))
            return {'CANCELLED'}
        report_done(self, self._job)
        return {'FINISHED'}


class OBA_OT_clear(bpy.types.Operator):
    """Remove the keyframes oba made and switch the Rigid Body World back on"""
    bl_idname = "oba.clear"
    bl_label = "Clear oba keyframes"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return context.scene is not None and bool(keyframes.keyed_objects(context.scene))

    def execute(self, context):
        count = keyframes.clear_keyframes(context.scene)
        self.report({'INFO'}, f"oba: keys removed from {count} objects")
        return {'FINISHED'}


classes = (OBA_OT_simulate, OBA_OT_clear)


def register():
    for c in classes:
        bpy.utils.register_class(c)


def unregister():
    for c in reversed(classes):
        bpy.utils.unregister_class(c)
