import re,shutil,subprocess
M='/work/main/'; W='/tmp/s32/wt/'
files=subprocess.check_output(['git','-C',M,'diff','--name-only','HEAD'],text=True).split()+subprocess.check_output(['git','-C',M,'ls-files','--others','--exclude-standard'],text=True).split()
for f in ['src/sheetflow/engine/simulation.cpp','src/sheetflow/contact/contact_forces.hpp','src/sheetflow/coupling/fluid_particle_forces.cpp','src/sheetflow/contact/neighbour_list.cpp','src/sheetflow/parallel/body_split.hpp']+files:
    if f.startswith('src/'): shutil.copy(M+f,W+f)
def edit(p, pairs, inc=True):
    s=open(W+p).read()
    if inc: s=s.replace('#include "','#include "sheetflow/parallel/wait_probe.hpp"\n#include "',1)
    for a,b in pairs:
        assert a in s, (p,a[:60])
        s=s.replace(a,b)
    open(W+p,'w').write(s)
edit('src/sheetflow/engine/simulation.cpp',[
("""    const ThreadPart me = this_thread_part();
    const std::size_t i0""","""    probe::at(0);
    const ThreadPart me = this_thread_part();
    const std::size_t i0"""),
("""    if (fluid_) fluid_->concentration_part(world_, me, &body_split_);
#pragma omp barrier
""","""    probe::at(1);
    if (fluid_) fluid_->concentration_part(world_, me, &body_split_);
    probe::at(2);
#pragma omp barrier
    probe::at(3);
"""),
("""      list_.rebuild_part(world_, me, &body_split_);
#pragma omp single
      list_.balanced_cuts(world_, static_cast<std::size_t>(threads), &body_split_);""","""      probe::at(24);
      list_.rebuild_part(world_, me, &body_split_);
      probe::at(25);
#pragma omp single
      list_.balanced_cuts(world_, static_cast<std::size_t>(threads), &body_split_);
      probe::at(26);"""),
("""    if (fluid_ && me.index == 0) fluid_->sum_concentration();""","""    probe::at(4);
    if (fluid_ && me.index == 0) fluid_->sum_concentration();
    probe::at(5);"""),
("""    if (kick_part) kick_range(world_.bodies, 0.5 * dt, /*refresh_angular_velocity=*/true, i0, i1);
    if (keep_flux_) flux_parts_[me.index] = sheetflow::solid_volume_flux(world_.bodies, i0, i1);
""","""    probe::at(20);
    if (kick_part) kick_range(world_.bodies, 0.5 * dt, /*refresh_angular_velocity=*/true, i0, i1);
    probe::at(21);
    if (keep_flux_) flux_parts_[me.index] = sheetflow::solid_volume_flux(world_.bodies, i0, i1);
    probe::at(22);
#pragma omp barrier
    probe::at(23);
""")])
edit('src/sheetflow/contact/contact_forces.hpp',[
("""  s.stats[t] = mine;
#pragma omp barrier
""","""  s.stats[t] = mine;
  probe::at(7);
#pragma omp barrier
  probe::at(8);
"""),("""  ContactStats mine;  // on this""","""  probe::at(6);
  ContactStats mine;  // on this""")])
edit('src/sheetflow/coupling/fluid_particle_forces.cpp',[
("""  first_pass(i0, i1,""","""  probe::at(9);
  first_pass(i0, i1,"""),
("""#pragma omp barrier
#pragma omp single
  {
    sum_parts(source_""","""  probe::at(10);
#pragma omp barrier
  probe::at(11);
#pragma omp single
  {
    sum_parts(source_"""),
("""  }  // the implicit barrier of `single`: every thread sees the new u and du/dt
""","""  }  // the implicit barrier of `single`: every thread sees the new u and du/dt
  probe::at(12);
""")])
edit('src/sheetflow/contact/neighbour_list.cpp',[("""  begin_rebuild(w, me.count);
  // (the single's end""","""  begin_rebuild(w, me.count);
  probe::at(27);
  // (the single's end"""),("""  find_part_pairs(w, me, split);
#pragma omp barrier
#pragma omp single
  finish_rebuild""","""  find_part_pairs(w, me, split);
  probe::at(28);
#pragma omp barrier
  probe::at(29);
#pragma omp single
  finish_rebuild""")])
