# How the two threads' cuts of the King bed fall (docs/PERFORMANCE.md, session 25): from the last snapshot of a
# run's snapshots.h5, the pair list rebuilt by brute force (surfaces within the skin, 0.2 x the mean d_n), the
# pairs cut in two by the engine's weights (touching 10, listed 1), and for each part the bodies of the other
# part that its pairs touch and the span [min, max) of all it touches.
#   /usr/bin/python3 cut_geometry.py RUN/snapshots.h5
import h5py, numpy as np, sys
f=h5py.File(sys.argv[1],'r')
g=lambda k: f[k][-1] if f[k].ndim>1 and f[k].shape[0]==f['time'].shape[0] else f[k][:]
print('t', f['time'][-1])
P=f['balls/position'][-1]; R=g('balls/radius'); B=g('balls/body'); fx=g('bodies/fixed'); dn=g('bodies/volume_equivalent_diameter')
L=np.array([0.02,0.01,0.08])
skin=0.2*dn[fx==0].mean()
d=P[None,:,:]-P[:,None,:]
for a in (0,1): d[:,:,a]-=L[a]*np.round(d[:,:,a]/L[a])
r2=(d**2).sum(-1); reach=R[:,None]+R[None,:]
I,J=np.nonzero(np.triu(r2<(reach+skin)**2,1))
m=~((fx[B[I]]==1)&(fx[B[J]]==1))&(B[I]!=B[J]); I,J=I[m],J[m]
touch=r2[I,J]<reach[I,J]**2
w=np.where(touch,10,1); cw=np.cumsum(w); c=np.searchsorted(cw, cw[-1]/2)
mob=np.where(fx==0)[0]; half=mob[len(mob)//2]; ballcut=np.where(B>=half)[0][0]
print('listed',len(I),'touching',touch.sum(),'pair cut ball',I[c],'ball cut', ballcut)
t0=np.arange(len(I))<c
b0=B[np.r_[I[t0],J[t0]]]; b1=B[np.r_[I[~t0],J[~t0]]]
print('thread0: foreign bodies', len(set(b0[b0>=half])), 'span', b0.min(), b0.max()+1, ' thread1: foreign', len(set(b1[b1<half])), 'span', b1.min(), b1.max()+1, 'body cut', half)
