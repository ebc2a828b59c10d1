#include "widgets/episode_summary.h"

#include <QObject>

#include "core/common/pose2.h"

namespace toponav::widgets {

QString episodeSummaryHtml(const FrameSnapshot& s) {
  const StepSample* m = s.samples.empty() ? nullptr : &s.samples.back();
  const QString measured =
      !m || !m->measured
          ? QObject::tr("no measurement")
          : (m->accepted ? QObject::tr("<font color=green>accepted</font>")
                         : QObject::tr("<font color=red>rejected by the gate</font>"));
  const QString kind = s.deliberate ? QObject::tr(" (genuine, deliberate)")
                       : s.genuine  ? QObject::tr(" (genuine)")
                                    : QObject::tr(" (won by a give-up)");
  QString state = s.finished
                      ? (s.success ? QObject::tr("<font color=green><b>success</b></font>") + kind
                                   : QObject::tr("<font color=red><b>failed</b></font>"))
                      : s.phase;
  return QObject::tr(
             "<b>%1</b><br>seed %2 · %3 · task %4 · %5<br><br>"
             "step <b>%6</b> · %7<br>macro target %8 · current target %9<br>"
             "progress %10 / %11 · macros %12 · FOUNDs %13 (%14 arrived)<br>%15<br><br>"
             "<b>true</b> x %16 m, z %17 m, yaw %18°<br><b>estimate</b> x %19 m, z %20 m, yaw %21° "
             "<i>(start frame)</i><br>error %22 m, %23° · σ %24 m, %25°<br>%26 matches, %27<br>"
             "RMSE so far %28 m, %29°<br><br>%30 · %34 bumps so far · objects in view %31<br>"
             "map: %32 nodes, %33 objects")
      .arg(s.plan && !s.plan->levelName.isEmpty()
               ? s.scene + QObject::tr("</b> · level <b>%1").arg(s.plan->levelName)
               : s.scene)
      .arg(s.seed)
      .arg(QString::fromStdString(s.settings.condition), QString::fromStdString(s.settings.task),
           QString::fromStdString(s.settings.policy))
      .arg(s.step)
      .arg(state)
      .arg(s.macroTarget)
      .arg(s.currentTarget)
      .arg(s.progress)
      .arg(s.numTargets)
      .arg(s.macros)
      .arg(s.founds)
      .arg(s.foundsArrived)
      .arg(s.lastFound.isEmpty() ? QObject::tr("no FOUND yet")
                                 : QObject::tr("last FOUND: ") + s.lastFound)
      .arg(s.trueStart.x(), 0, 'f', 2)
      .arg(s.trueStart.z(), 0, 'f', 2)
      .arg(rad2deg(s.trueStart.yaw()), 0, 'f', 1)
      .arg(s.estStart.x(), 0, 'f', 2)
      .arg(s.estStart.z(), 0, 'f', 2)
      .arg(rad2deg(s.estStart.yaw()), 0, 'f', 1)
      .arg(m ? m->posError : 0.0, 0, 'f', 3)
      .arg(m ? m->yawErrorDeg : 0.0, 0, 'f', 2)
      .arg(m ? m->sigmaPos : 0.0, 0, 'f', 3)
      .arg(m ? m->sigmaYawDeg : 0.0, 0, 'f', 2)
      .arg(m ? m->matches : 0)
      .arg(measured)
      .arg(s.posRmse, 0, 'f', 3)
      .arg(s.yawRmseDeg, 0, 'f', 2)
      .arg(s.collided ? QObject::tr("<font color=red>collided</font>") : QObject::tr("free"))
      .arg(s.visibleObjects)
      .arg(s.nodes.size())
      .arg(s.objects.size())
      .arg(s.bumps);
}

}  // namespace toponav::widgets
