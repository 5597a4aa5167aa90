"""A cluster that lets in only its own: the certificates of ``python -m uav_explorer.study.sweep.tls``, a TLS
scheduler on loopback that admits a client holding them and refuses one without them or with another
CA's, the sweep's ``--tls`` checks, and an embedded cluster that listens on loopback only."""
import argparse
import datetime
import json
import os
import socket
import ssl
import stat

import psutil
import pytest
import yaml
from cryptography import x509
from distributed import Client

from uav_explorer.study.sweep import args as sweep_args
from uav_explorer.study.sweep import cluster as sweep_cluster
from uav_explorer.study.sweep import tls
from uav_explorer.study.sweep.args import SweepError

#: [s] for a client to connect: a scheduler on loopback answers in milliseconds
TIMEOUT = 3


@pytest.fixture(scope='module')
def certs(tmp_path_factory):
    return str(tmp_path_factory.mktemp('tls') / 'certs')


@pytest.fixture(scope='module')
def made(certs):
    return tls.make_certificates(certs, ['ws1.lab', '10.0.0.5'], days=30)


@pytest.fixture(scope='module')
def others(tmp_path_factory):
    """A second set of certificates, of another CA: what a stranger's machine would hold."""
    d = str(tmp_path_factory.mktemp('tls') / 'others')
    tls.make_certificates(d)
    return d


def load(path):
    with open(path, 'rb') as f:
        return x509.load_pem_x509_certificate(f.read())


# -- the command ---------------------------------------------------------------------------------------

def test_the_command_writes_a_ca_a_certificate_its_private_key_and_dask_settings(certs, made):
    assert sorted(os.path.basename(p) for p in made.values()) == sorted(tls.FILES)
    assert stat.S_IMODE(os.stat(os.path.join(certs, tls.KEY)).st_mode) == 0o600
    assert stat.S_IMODE(os.stat(certs).st_mode) == 0o700
    assert not [f for f in os.listdir(certs) if f not in tls.FILES]   # no CA key, no temporary file
    ca, cert = load(os.path.join(certs, tls.CA)), load(os.path.join(certs, tls.CERT))
    assert ca.extensions.get_extension_for_class(x509.BasicConstraints).value.ca
    assert not cert.extensions.get_extension_for_class(x509.BasicConstraints).value.ca
    assert cert.issuer == ca.subject
    san = cert.extensions.get_extension_for_class(x509.SubjectAlternativeName).value
    assert sorted(san.get_values_for_type(x509.DNSName)) == ['localhost', 'ws1.lab']
    assert sorted(str(ip) for ip in san.get_values_for_type(x509.IPAddress)) == ['10.0.0.5', '127.0.0.1']
    left = tls.not_valid_after(made[tls.CERT]) - datetime.datetime.now(datetime.timezone.utc)
    assert datetime.timedelta(days=29) < left <= datetime.timedelta(days=30)
    assert tls.not_valid_after(made[tls.CA]) == tls.not_valid_after(made[tls.CERT])
    p = tls.paths(certs)
    with open(made[tls.CONFIG]) as f:
        comm = yaml.safe_load(f)['distributed']['comm']
    assert comm['require-encryption'] is True and comm['tls']['ca-file'] == p['ca']
    for role in ('scheduler', 'worker', 'client'):
        assert comm['tls'][role] == {'cert': p['cert'], 'key': p['key']}


def test_the_command_refuses_to_overwrite_unless_forced_and_prints_the_recipe(tmp_path, capsys):
    d = str(tmp_path / 'c')
    assert tls.main([d, '--hosts', 'a.lab,b.lab', '--days', '2']) == 0
    out = capsys.readouterr().out
    assert 'dask scheduler --port 8786' in out and '--tls-cert %s' % os.path.join(d, tls.CERT) in out
    assert 'dask worker tls://SCHEDULER:8786' in out and '--scheduler tls://SCHEDULER:8786 --tls %s' % d in out
    before = open(os.path.join(d, tls.CA)).read()
    assert tls.main([d]) == 2
    assert 'already holds ca.pem' in capsys.readouterr().err
    assert open(os.path.join(d, tls.CA)).read() == before
    os.chmod(os.path.join(d, tls.KEY), 0o644)
    assert tls.main([d, '--force']) == 0
    assert open(os.path.join(d, tls.CA)).read() != before
    assert stat.S_IMODE(os.stat(os.path.join(d, tls.KEY)).st_mode) == 0o600


@pytest.mark.parametrize('hosts, expect', [('has space', 'neither'), ('a..b', 'neither'), ('dück', 'neither')])
def test_a_host_that_cannot_be_in_a_certificate_is_refused(tmp_path, hosts, expect):
    with pytest.raises(tls.TLSError, match=expect):
        tls.make_certificates(str(tmp_path / 'c'), hosts)
    assert not os.path.exists(tmp_path / 'c')


# -- a TLS scheduler on loopback -----------------------------------------------------------------------

@pytest.fixture(scope='module')
def tls_cluster(certs, made):
    """A TLS scheduler and worker on tls://127.0.0.1, in-process, holding the certificates."""
    from distributed import LocalCluster
    from distributed.security import Security
    p = tls.paths(certs)
    full = Security(tls_ca_file=p['ca'], require_encryption=True,
                    tls_scheduler_cert=p['cert'], tls_scheduler_key=p['key'],
                    tls_worker_cert=p['cert'], tls_worker_key=p['key'],
                    tls_client_cert=p['cert'], tls_client_key=p['key'])
    cluster = LocalCluster(n_workers=1, threads_per_worker=1, processes=False, protocol='tls://', host='127.0.0.1',
                           security=full, resources={'trial': 1}, **sweep_cluster.LOCAL_LISTEN)
    yield cluster
    cluster.close()


def test_a_client_with_the_certificates_connects_and_runs_a_task(tls_cluster, certs):
    assert tls_cluster.scheduler_address.startswith('tls://127.0.0.1:')
    with Client(tls_cluster.scheduler_address, security=tls.security(certs), timeout=TIMEOUT) as c:
        assert c.submit(lambda x: x + 1, 41).result(timeout=TIMEOUT) == 42
        assert all(w.startswith('tls://') for w in c.scheduler_info()['workers'])


def test_the_sweep_with_tls_finds_the_workers_slots(tls_cluster, certs):
    a = argparse.Namespace(scheduler=tls_cluster.scheduler_address, scheduler_file=None, tls=certs,
                           worker_wait=TIMEOUT, jobs=1)
    c = sweep_cluster.Cluster(a)
    try:
        assert c.slots() == 1
    finally:
        c.close()


@pytest.mark.parametrize('how, error, expect', [
    ('tcp', OSError, None),                                 # CommClosedError: the scheduler hangs up
    ('tls without certificates', TypeError, 'ssl_context'),  # Dask will not even try
    ('another CA', OSError, 'certificate'),                 # FatalCommClosedError: the handshake fails
])
def test_a_client_without_the_clusters_certificates_is_refused(tls_cluster, certs, others, how, error, expect):
    address = tls_cluster.scheduler_address
    kw = {'security': tls.security(others)} if how == 'another CA' else {}
    if how == 'tcp':
        address = address.replace('tls://', 'tcp://')
    with pytest.raises(error, match=expect):
        Client(address, timeout=TIMEOUT, **kw).close()
    with Client(tls_cluster.scheduler_address, security=tls.security(certs), timeout=TIMEOUT) as c:
        assert c.submit(abs, -1).result(timeout=TIMEOUT) == 1   # it was refused, not down


def tls_session(address, ca, cert=None, key=None):
    """What a bare TLS client trusting ``ca`` gets from a Dask listener: 'open' (data, or silence while the
    listener waits for it), or 'refused' (the listener hung up)."""
    host, port = address[len('tls://'):].rsplit(':', 1)
    ctx = ssl.create_default_context(cafile=ca)
    ctx.check_hostname = False
    if cert:
        ctx.load_cert_chain(cert, key)
    try:
        with socket.create_connection((host, int(port)), timeout=TIMEOUT) as raw:
            with ctx.wrap_socket(raw, server_hostname=host) as s:
                s.settimeout(1.0)
                return 'open' if s.recv(1) else 'refused'   # TLS 1.3: a refusal comes after the handshake
    except socket.timeout:
        return 'open'
    except (ssl.SSLError, ConnectionError):
        return 'refused'


def test_the_scheduler_hangs_up_on_a_tls_client_that_shows_no_certificate(tls_cluster, certs):
    p = tls.paths(certs)
    assert tls_session(tls_cluster.scheduler_address, p['ca']) == 'refused'
    assert tls_session(tls_cluster.scheduler_address, p['ca'], p['cert'], p['key']) == 'open'


def test_the_sweep_with_another_cas_certificates_is_refused_naming_the_scheduler(tls_cluster, others):
    a = argparse.Namespace(scheduler=tls_cluster.scheduler_address, scheduler_file=None, tls=others,
                           worker_wait=TIMEOUT, jobs=1)
    with pytest.raises(SweepError, match='--scheduler %s: cannot reach' % tls_cluster.scheduler_address):
        sweep_cluster.Cluster(a)


# -- the embedded cluster ------------------------------------------------------------------------------

def listening():
    return {(c.laddr.ip, c.laddr.port) for c in psutil.Process().net_connections('inet')
            if c.status == psutil.CONN_LISTEN}


def test_the_embedded_cluster_talks_in_process_and_listens_on_loopback_only():
    before = listening()
    c = sweep_cluster.Cluster(argparse.Namespace(scheduler=None, scheduler_file=None, jobs=1, worker_wait=TIMEOUT))
    try:
        address = c.client.scheduler.address
        assert address.startswith('inproc://') or address.startswith('tls://127.0.0.1:') or \
            address.startswith('tcp://127.0.0.1:'), address
        assert all(w.startswith(('inproc://', 'tls://127.0.0.1:', 'tcp://127.0.0.1:'))
                   for w in c.client.scheduler_info()['workers'])
        # its HTTP servers (health, metrics; no dashboard) are its only sockets
        assert {ip for ip, _ in listening() - before} <= {'127.0.0.1'}
    finally:
        c.close()


# -- the sweep's checks (no cluster) -------------------------------------------------------------------

def sweep(tmp_path, *extra):
    return sweep_args.parser().parse_args(['--worlds', 'single_target', '--strategies', 'frontier',
                                           '--out', str(tmp_path / 'out')] + list(extra))


def test_tls_with_a_tls_scheduler_and_the_certificates_is_taken(tmp_path, certs, made):
    a = sweep(tmp_path, '--scheduler', 'tls://10.0.0.5:8786', '--tls', certs)
    sweep_args.check_args(a)
    assert a.tls_files == tls.paths(certs)


@pytest.mark.parametrize('extra, expect', [
    (['--scheduler', 'tcp://10.0.0.5:8786', '--tls', '{certs}'],
     r'--tls .*: --scheduler tcp://10.0.0.5:8786 is not a tls://'),
    (['--scheduler', '10.0.0.5:8786', '--tls', '{certs}'], 'is not a tls:// address'),
    (['--scheduler', 'tls://10.0.0.5:8786'], '--scheduler tls://10.0.0.5:8786 is a TLS scheduler: pass --tls DIR'),
    (['--scheduler-file', '{file}'], r'--scheduler-file .*: its address tls://10.0.0.5:8786 is a TLS .* --tls DIR'),
    (['--tls', '{certs}'], 'is for a running TLS scheduler'),
    (['--scheduler', 'tls://10.0.0.5:8786', '--tls', '{tmp}/none'], r'none is not a folder'),
    (['--scheduler', 'tls://10.0.0.5:8786', '--tls', '{broken}'], r'cannot read .*cluster.key'),
    (['--scheduler', 'tls://10.0.0.5:8786', '--tls', '{mixed}'], r'cluster.pem and .*cluster.key are not a '
                                                                 r'certificate \(PEM\) and its key'),
    (['--scheduler', 'tls://10.0.0.5:8786', '--tls', '{badca}'], r'ca.pem is not a CA certificate'),
])
def test_tls_and_the_scheduler_address_must_agree_before_anything_runs(tmp_path, certs, made, others, extra, expect):
    file = tmp_path / 'scheduler.json'
    file.write_text(json.dumps({'address': 'tls://10.0.0.5:8786'}))
    folders = {}
    for name in ('broken', 'mixed', 'badca'):
        folders[name] = tmp_path / name
        folders[name].mkdir()
        for f in tls.FILES:
            (folders[name] / f).write_bytes(open(os.path.join(certs, f), 'rb').read())
    (folders['broken'] / tls.KEY).unlink()
    (folders['broken'] / tls.KEY).mkdir()                # unreadable, even for root
    (folders['mixed'] / tls.KEY).write_bytes(open(os.path.join(others, tls.KEY), 'rb').read())
    (folders['badca'] / tls.CA).write_text('not a certificate\n')
    subs = dict(certs=certs, file=str(file), tmp=str(tmp_path), **{k: str(v) for k, v in folders.items()})
    a = sweep(tmp_path, *[x.format(**subs) for x in extra])
    with pytest.raises(SweepError, match=expect):
        sweep_args.check_args(a)
    assert not os.path.exists(tmp_path / 'out')             # refused before the sweep's folder was made
