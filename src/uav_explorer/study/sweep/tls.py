"""Certificates for a sweep's Dask cluster that lets in only its own: a self-signed CA and one
certificate signed by it, which the scheduler, the workers and the sweep all present. ROS-free.

A plain ``dask scheduler`` (like a ROS 1 master) accepts anyone who can reach its port, and a Dask
client may run any code on the workers. With TLS, every connection is encrypted and both ends must
show a certificate signed by the cluster's CA, so only the machines holding the folder get in.

Usage::

    python -m uav_explorer.study.sweep.tls DIR [--hosts H1,H2,...] [--days N] [--force]

writes ``DIR/ca.pem`` (the CA's certificate), ``DIR/cluster.pem`` and ``DIR/cluster.key`` (the
cluster's certificate and key, mode 0600) and ``DIR/dask-tls.yaml`` (the same as Dask settings, for
``DASK_CONFIG=DIR``). The CA's own key is never written: nobody can sign another certificate for the
cluster, and a new folder (``--force``) shuts out every copy of the old one. Dask checks that the
peer's certificate is signed by the CA, not the host names in it (``check_hostname`` is off in
``distributed.security``); the names (``--hosts``, plus localhost and 127.0.0.1) are for other TLS
tools. Then (the command prints these with its paths; docs/sweeps.md, "Three ways to run a sweep")::

    dask scheduler --port 8786 --dashboard-address 127.0.0.1:8787 \
        --tls-ca-file DIR/ca.pem --tls-cert DIR/cluster.pem --tls-key DIR/cluster.key
    dask worker tls://SCHEDULER:8786 --nthreads N --resources trial=N --dashboard-address 127.0.0.1:0 \
        --tls-ca-file DIR/ca.pem --tls-cert DIR/cluster.pem --tls-key DIR/cluster.key
    sweep ... --scheduler tls://SCHEDULER:8786 --tls DIR

or ``DASK_CONFIG=DIR dask scheduler --protocol tls ...`` and ``DASK_CONFIG=DIR dask worker ...`` where
the folder is at the path it was written at (dask-tls.yaml names the files by that path). The HTTP
pages of the scheduler and workers are not covered by TLS: ``--dashboard-address 127.0.0.1:...``
keeps them on their machine.
"""
import argparse
import datetime
import ipaddress
import os
import shlex
import ssl
import sys

import yaml

#: what the command writes into DIR
CA, CERT, KEY, CONFIG = 'ca.pem', 'cluster.pem', 'cluster.key', 'dask-tls.yaml'
FILES = (CA, CERT, KEY, CONFIG)
#: names every certificate holds besides --hosts: a scheduler, worker or sweep on one machine
LOOPBACK = ('localhost', '127.0.0.1')
#: [days] a certificate is valid by default
DAYS = 365
#: [s] of validity before now, for a machine whose clock is a little behind
CLOCK_SKEW = 3600


class TLSError(ValueError):
    """The folder cannot be written, or does not hold a usable set of certificates; the message says why."""


def paths(folder):
    """The CA, certificate and key files of a folder, by name: ``{'ca': …, 'cert': …, 'key': …}``."""
    return {'ca': os.path.join(folder, CA), 'cert': os.path.join(folder, CERT), 'key': os.path.join(folder, KEY)}


def host_names(hosts):
    """``--hosts`` (names or IP addresses, a list or one comma-separated string) with localhost and
    127.0.0.1, each once, in order.

    Raises:
        TLSError: a name that cannot be in a certificate (spaces, non-ASCII, empty labels).
    """
    if isinstance(hosts, str):
        hosts = [hosts]
    out = []
    for item in list(hosts or []) + list(LOOPBACK):
        for h in (x.strip() for x in item.split(',')):
            if not h:
                continue
            try:
                h = str(ipaddress.ip_address(h.strip('[]')))
            except ValueError:
                h = h.lower().rstrip('.')
                if not h.isascii() or any(not label or ' ' in label for label in h.split('.')):
                    raise TLSError('--hosts: %r is neither a host name nor an IP address' % item)
            if h not in out:
                out.append(h)
    return out


def make_certificates(folder, hosts=(), days=DAYS, force=False):
    """Writes the CA, the cluster's certificate and key and dask-tls.yaml into ``folder``.

    Returns:
        {file name: path} of what was written.
    Raises:
        TLSError: a file is already there (and not ``force``), ``days`` < 1, a bad host name, or the
            folder cannot be written.
    """
    from cryptography import x509
    from cryptography.hazmat.primitives import hashes, serialization
    from cryptography.hazmat.primitives.asymmetric import ec
    from cryptography.x509.oid import ExtendedKeyUsageOID, NameOID

    if days < 1:
        raise TLSError('--days must be at least 1, got %d' % days)
    names = host_names(hosts)
    folder = os.path.abspath(folder)
    there = [f for f in FILES if os.path.lexists(os.path.join(folder, f))]
    if there and not force:
        raise TLSError('%s already holds %s: use another folder, or --force to replace them (every machine '
                       'holding the old ones is then shut out)' % (folder, ', '.join(there)))
    now = datetime.datetime.now(datetime.timezone.utc).replace(tzinfo=None, microsecond=0)
    start, end = now - datetime.timedelta(seconds=CLOCK_SKEW), now + datetime.timedelta(days=days)
    sans = [x509.IPAddress(ipaddress.ip_address(h)) if _is_ip(h) else x509.DNSName(h) for h in names]

    ca_key = ec.generate_private_key(ec.SECP256R1())
    ca_name = x509.Name([x509.NameAttribute(NameOID.ORGANIZATION_NAME, 'uav_explorer sweep'),
                         x509.NameAttribute(NameOID.COMMON_NAME, 'uav_explorer sweep CA %s' % os.urandom(4).hex())])
    ca = (x509.CertificateBuilder().subject_name(ca_name).issuer_name(ca_name)
          .public_key(ca_key.public_key()).serial_number(x509.random_serial_number())
          .not_valid_before(start).not_valid_after(end)
          .add_extension(x509.BasicConstraints(ca=True, path_length=0), critical=True)
          .add_extension(x509.KeyUsage(digital_signature=False, content_commitment=False, key_encipherment=False,
                                       data_encipherment=False, key_agreement=False, key_cert_sign=True,
                                       crl_sign=True, encipher_only=False, decipher_only=False), critical=True)
          .add_extension(x509.SubjectKeyIdentifier.from_public_key(ca_key.public_key()), critical=False)
          .sign(ca_key, hashes.SHA256()))

    key = ec.generate_private_key(ec.SECP256R1())
    name = x509.Name([x509.NameAttribute(NameOID.ORGANIZATION_NAME, 'uav_explorer sweep'),
                      x509.NameAttribute(NameOID.COMMON_NAME, 'uav_explorer sweep cluster')])
    cert = (x509.CertificateBuilder().subject_name(name).issuer_name(ca_name)
            .public_key(key.public_key()).serial_number(x509.random_serial_number())
            .not_valid_before(start).not_valid_after(end)
            .add_extension(x509.BasicConstraints(ca=False, path_length=None), critical=True)
            .add_extension(x509.KeyUsage(digital_signature=True, content_commitment=False, key_encipherment=False,
                                         data_encipherment=False, key_agreement=True, key_cert_sign=False,
                                         crl_sign=False, encipher_only=False, decipher_only=False), critical=True)
            # one certificate for every role: the scheduler serves, workers and the sweep connect
            .add_extension(x509.ExtendedKeyUsage([ExtendedKeyUsageOID.SERVER_AUTH, ExtendedKeyUsageOID.CLIENT_AUTH]),
                           critical=False)
            .add_extension(x509.SubjectAlternativeName(sans), critical=False)
            .add_extension(x509.SubjectKeyIdentifier.from_public_key(key.public_key()), critical=False)
            .add_extension(x509.AuthorityKeyIdentifier.from_issuer_public_key(ca_key.public_key()), critical=False)
            .sign(ca_key, hashes.SHA256()))

    pem = serialization.Encoding.PEM
    p = paths(folder)
    settings = {'distributed': {'comm': {'require-encryption': True, 'tls': {
        'ca-file': p['ca'],
        'scheduler': {'cert': p['cert'], 'key': p['key']},
        'worker': {'cert': p['cert'], 'key': p['key']},
        'client': {'cert': p['cert'], 'key': p['key']}}}}}
    header = ('# Dask settings of a cluster that lets in only its own (python -m uav_explorer.study.sweep.tls),\n'
              '# made %s UTC, valid until %s UTC, for %s.\n'
              '# The files are named by the path they were written at: DASK_CONFIG=%s\n'
              '# works where the folder is at that path; elsewhere use the --tls-* flags.\n'
              % (now.isoformat(' '), end.isoformat(' '), ', '.join(names), folder))
    contents = [(CA, ca.public_bytes(pem), 0o644),
                (CERT, cert.public_bytes(pem), 0o644),
                (KEY, key.private_bytes(pem, serialization.PrivateFormat.PKCS8, serialization.NoEncryption()), 0o600),
                (CONFIG, (header + yaml.safe_dump(settings, sort_keys=False)).encode(), 0o644)]
    try:
        os.makedirs(folder, mode=0o700, exist_ok=True)
        written = {}
        for fname, data, mode in contents:
            written[fname] = _write(os.path.join(folder, fname), data, mode)
    except OSError as e:
        raise TLSError('cannot write into %s: %s' % (folder, e.strerror or e))
    return written


def _is_ip(h):
    try:
        ipaddress.ip_address(h)
        return True
    except ValueError:
        return False


def _write(path, data, mode):
    """Writes ``data`` to ``path`` through a temporary file of that mode (a key is never readable by others,
    not even for a moment) and one rename."""
    tmp = '%s.tmp-%d' % (path, os.getpid())
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, mode)
    try:
        os.fchmod(fd, mode)   # whatever the umask
        with os.fdopen(fd, 'wb') as f:
            f.write(data)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def check_folder(folder):
    """The CA, certificate and key files of ``folder`` (:func:`paths`), checked as TLS will read them:
    each one readable, the CA a certificate, the key the certificate's, the certificate not expired.

    Raises:
        TLSError: naming the file and what is wrong with it.
    """
    p = paths(folder)
    if not os.path.isdir(folder):
        raise TLSError('%s is not a folder (make one with: python -m uav_explorer.study.sweep.tls %s)'
                       % (folder, folder))
    for f in p.values():
        try:
            with open(f, 'rb'):
                pass
        except OSError as e:
            raise TLSError('cannot read %s: %s' % (f, e.strerror or e))
    try:
        ctx = ssl.create_default_context(ssl.Purpose.SERVER_AUTH, cafile=p['ca'])
    except (ssl.SSLError, OSError) as e:
        raise TLSError('%s is not a CA certificate (PEM): %s' % (p['ca'], e))
    try:
        ctx.load_cert_chain(p['cert'], p['key'])
    except (ssl.SSLError, OSError) as e:
        raise TLSError('%s and %s are not a certificate (PEM) and its key: %s' % (p['cert'], p['key'], e))
    for f in (p['ca'], p['cert']):
        end = not_valid_after(f)
        if end is not None and end < datetime.datetime.now(datetime.timezone.utc):
            raise TLSError('%s expired on %s UTC: make new certificates (python -m uav_explorer.study.sweep.tls '
                           '%s --force) and copy them to every machine' % (f, end.strftime('%Y-%m-%d %H:%M'), folder))
    return p


def not_valid_after(path):
    """When the (first) certificate of a PEM file expires (aware, UTC), or None if it cannot be read."""
    try:
        from cryptography import x509
        with open(path, 'rb') as f:
            cert = x509.load_pem_x509_certificate(f.read())
    except (ImportError, OSError, ValueError):
        return None
    end = getattr(cert, 'not_valid_after_utc', None)   # cryptography >= 42
    return end if end is not None else cert.not_valid_after.replace(tzinfo=datetime.timezone.utc)


def security(folder):
    """The ``distributed.security.Security`` of a client (the sweep) holding the folder's certificates."""
    from distributed.security import Security
    p = check_folder(folder)
    return Security(tls_ca_file=p['ca'], tls_client_cert=p['cert'], tls_client_key=p['key'], require_encryption=True)


def commands(folder):
    """The lines that start a scheduler, a worker and a sweep with the folder's certificates."""
    p = {k: _quote(v) for k, v in paths(os.path.abspath(folder)).items()}
    flags = '--tls-ca-file %(ca)s --tls-cert %(cert)s --tls-key %(key)s' % p
    return ['on the scheduler machine (the dashboard on this machine only):',
            '  dask scheduler --port 8786 --dashboard-address 127.0.0.1:8787 ' + flags,
            'on each machine that runs trials (N: trials at once):',
            '  dask worker tls://SCHEDULER:8786 --nthreads N --resources trial=N --dashboard-address 127.0.0.1:0 '
            + flags,
            'then the sweep, from any of them:',
            '  rosrun uav_explorer sweep ... --scheduler tls://SCHEDULER:8786 --tls %s --out DIR'
            % _quote(os.path.abspath(folder)),
            'or, where the folder is at this path, the same settings from its dask-tls.yaml:',
            '  DASK_CONFIG=%s dask scheduler --protocol tls --port 8786 --dashboard-address 127.0.0.1:8787'
            % _quote(os.path.abspath(folder))]


def _quote(s):
    return shlex.quote(s)


def parser():
    ap = argparse.ArgumentParser(prog='python -m uav_explorer.study.sweep.tls',
                                 description='Writes a self-signed CA and a certificate and key signed by it '
                                 'for a sweep\'s Dask cluster (scheduler, workers and the sweep), and dask-tls.yaml.')
    ap.add_argument('dir', metavar='DIR', help='the folder to write (made if missing); copy it to every machine')
    ap.add_argument('--hosts', default='', metavar='H1,H2,...',
                    help='the machines\' names or IP addresses to put in the certificate (localhost and 127.0.0.1 '
                    'are always in it; Dask itself checks the CA, not the names)')
    ap.add_argument('--days', type=int, default=DAYS, metavar='N',
                    help='how long the certificates are valid (default %(default)s)')
    ap.add_argument('--force', action='store_true', help='replace certificates already in DIR')
    return ap


def main(argv=None, stream=None):
    stream = stream or sys.stdout
    a = parser().parse_args(argv)
    try:
        written = make_certificates(a.dir, a.hosts, a.days, a.force)
    except TLSError as e:
        sys.stderr.write('tls: refused: %s\n' % e)
        return 2
    end = not_valid_after(written[CERT])
    stream.write('tls: wrote %s\n' % ', '.join('%s%s' % (p, ' (mode 0600)' if f == KEY else '')
                                               for f, p in written.items()))
    stream.write('tls: a CA and a certificate for %s, valid until %s UTC; the CA\'s key was not kept\n'
                 % (', '.join(host_names(a.hosts)), end.strftime('%Y-%m-%d %H:%M') if end else '?'))
    stream.write('tls: copy %s to every machine of the cluster (scp -pr keeps the key private), then\n'
                 % os.path.abspath(a.dir))
    for line in commands(a.dir):
        stream.write('  %s\n' % line)
    return 0


if __name__ == '__main__':
    sys.exit(main())
